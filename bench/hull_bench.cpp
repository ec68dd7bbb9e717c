// Convex hull of a million points uniform in a ball, the size the issue compares with qhull,
// manifold-3d and quickhull3d; the same points go to quickhull3d in scripts/bench_peers.mjs.
#include "bench.h"
#include "core/geometry/random.h"
#include "core/hull/convex_hull_3d.h"

namespace polylab::bench {

namespace {

Progress quiet;
ConvexHull3d result;

const std::vector<Vec3>& ball() {
  static const std::vector<Vec3> points = [] {
    std::vector<Vec3> p;
    Random random(2026);
    while (p.size() < 1000000) {
      // One statement each: GCC and Clang evaluate a constructor's arguments in other orders.
      const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
      if (x * x + y * y + z * z <= 1) p.emplace_back(x, y, z);
    }
    return p;
  }();
  return points;
}

const Registrar hull({"hull.convex_3d_1M_ball", "points",
                      [] {
                        result = ConvexHull3d();
                        result = convex_hull_3d(ball(), quiet);
                        return double(ball().size());
                      },
                      3,
                      [] {
                        report_figure("faces", double(result.triangles.size()));
                        report_figure("memory_mb", memory_mb());
                      }},
                     [] { ball(); });

}  // namespace

void write_ball_points(const std::string& path) {
  write_raw_doubles(path, ball().data()->data(), 3 * ball().size());
}

}  // namespace polylab::bench
