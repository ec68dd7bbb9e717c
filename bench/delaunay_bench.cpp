// 2D Delaunay of a million points uniform in the unit square, the size the issue compares with
// delaunator and CGAL; the same points go to delaunator in scripts/bench_peers.mjs. Also
// Delaunay refinement of a polygon with a hole to 30 degrees and a million triangles, the 3D
// Delaunay tetrahedralization of points in a ball, and the alpha shape of a scanned sphere.
#include <cmath>

#include "bench.h"
#include "core/delaunay/alpha_shape.h"
#include "core/delaunay/delaunay_2d.h"
#include "core/delaunay/delaunay_3d.h"
#include "core/delaunay/refine_2d.h"
#include "core/geometry/random.h"

namespace polylab::bench {

namespace {

Progress quiet;
Delaunay2d result;

const std::vector<Vec2>& square() {
  static const std::vector<Vec2> points = [] {
    std::vector<Vec2> p;
    Random random(2027);
    for (int i = 0; i < 1000000; ++i) {
      const double x = random.uniform(), y = random.uniform();  // in this order everywhere
      p.emplace_back(x, y);
    }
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

// An L-shaped outline with a square hole, as constraints, refined to 30° and an area that
// gives about a million triangles.
Refined2d refined;
const Registrar refine({"delaunay.refine_30deg_1M", "triangles",
                        [] {
                          refined = Refined2d();
                          const std::vector<Vec2> corners = {
                              {0, 0}, {2, 0},     {2, 1},     {1, 1},     {1, 2},
                              {0, 2}, {0.2, 0.2}, {0.4, 0.2}, {0.4, 0.4}, {0.2, 0.4}};
                          Delaunay2dParams params;
                          for (uint32_t k = 0; k < 6; ++k)
                            params.constraints.emplace_back(k, (k + 1) % 6);
                          for (uint32_t k = 0; k < 4; ++k)
                            params.constraints.emplace_back(6 + k, 6 + (k + 1) % 4);
                          params.inside_only = true;
                          Refine2dParams r;
                          r.min_angle = 30;
                          r.max_area_fraction = 1.0 / 700000;
                          refined = delaunay_refine_2d(corners, params, r, quiet);
                          return double(refined.triangulation.triangles.size());
                        },
                        3,
                        [] {
                          report_figure("new_points", double(refined.new_points.size()));
                          report_figure("memory_mb", memory_mb());
                        }},
                       [] {});

const std::vector<Vec3>& ball() {
  static const std::vector<Vec3> points = [] {
    std::vector<Vec3> p;
    Random random(2028);
    while (p.size() < 200000) {
      const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
      if (x * x + y * y + z * z <= 1) p.emplace_back(x, y, z);
    }
    return p;
  }();
  return points;
}

Delaunay3d tetrahedra;
const Registrar delaunay_3d_ball({"delaunay.3d_200k_ball", "points",
                                  [] {
                                    tetrahedra = Delaunay3d();
                                    tetrahedra = delaunay_3d(ball(), quiet);
                                    return double(ball().size());
                                  },
                                  3,
                                  [] {
                                    report_figure("tetrahedra",
                                                  double(tetrahedra.tetrahedra.size()));
                                    report_figure("memory_mb", memory_mb());
                                  }},
                                 [] { ball(); });

// A scan of the unit sphere: noise of 0.02% along the normal, half the density on one side.
// Made without std::log or std::sin (Box-Muller), whose last bits differ between the C
// libraries of the CLI and of wasm: directions by rejection from the cube, noise as a sum of
// uniforms; and the random numbers drawn one statement each, since the compilers evaluate a
// constructor's arguments in different orders. So both measure the same points.
const std::vector<Vec3>& scan() {
  static const std::vector<Vec3> points = [] {
    std::vector<Vec3> p;
    Random random(2029);
    while (p.size() < 100000) {
      const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
      const double r2 = x * x + y * y + z * z;
      if (r2 > 1 || r2 < 1e-6) continue;
      const double r = std::sqrt(r2);
      if (x < 0 && random.uniform() < 0.5) continue;
      double noise = -6;  // Irwin-Hall: the sum of 12 uniforms, less 6, is nearly N(0, 1)
      for (int k = 0; k < 12; ++k) noise += random.uniform();
      const double scale = (1 + 0.0002 * noise) / r;
      p.emplace_back(x * scale, y * scale, z * scale);
    }
    return p;
  }();
  return points;
}

AlphaShape shape;
const Registrar alpha({"recon.alpha_shape_100k_scan", "points",
                       [] {
                         shape = AlphaShape();
                         shape = alpha_shape(scan(), 0.05, quiet);
                         return double(scan().size());
                       },
                       3,
                       [] {
                         report_figure("faces", double(shape.triangles.size()));
                         report_figure("tetrahedra", double(shape.tetrahedra));
                         report_figure("solid", double(shape.solid_tetrahedra));
                         report_figure("memory_mb", memory_mb());
                       }},
                      [] { scan(); });

}  // namespace

void write_square_points(const std::string& path) {
  write_raw_doubles(path, square().data()->data(), 2 * square().size());
}

}  // namespace polylab::bench
