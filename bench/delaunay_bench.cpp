// 2D Delaunay of a million points uniform in the unit square, the size the issue compares with
// delaunator and CGAL; the same points go to delaunator in scripts/bench_peers.mjs.
#include "bench.h"
#include "core/delaunay/delaunay_2d.h"
#include "core/geometry/random.h"

namespace polylab::bench {

namespace {

Progress quiet;
Delaunay2d result;

const std::vector<Vec2>& square() {
  static const std::vector<Vec2> points = [] {
    std::vector<Vec2> p;
    Random random(2027);
    for (int i = 0; i < 1000000; ++i) p.emplace_back(random.uniform(), random.uniform());
    return p;
  }();
  return points;
}

const Registrar delaunay({"delaunay.2d_1M_uniform", "points",
                          [] {
                            result = Delaunay2d();
                            result = delaunay_2d(square(), {}, quiet);
                            return double(square().size());
                          },
                          3,
                          [] {
                            report_figure("triangles", double(result.triangles.size()));
                            report_figure("memory_mb", memory_mb());
                          }},
                         [] { square(); });

}  // namespace

void write_square_points(const std::string& path) {
  write_raw_doubles(path, square().data()->data(), 2 * square().size());
}

}  // namespace polylab::bench
