// Picking through the BVH on a million triangles, as the 3D view does (a click's ray cast in
// the core), and the build it needs first (at the first pick); the BSP tree's build and the
// same rays through it, beside the BVH; closest points through the BVH and the OBB tree.
#include <cmath>
#include <memory>

#include "bench.h"
#include "core/geometry/random.h"
#include "core/samples/samples.h"
#include "core/spatial/bsp_tree.h"
#include "core/spatial/obb_tree.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab::bench {

namespace {

const HalfedgeMesh& torus_1M() {
  static const HalfedgeMesh mesh = make_torus(1.0, 0.4, 1000, 500);  // 500k quads
  return mesh;
}

std::unique_ptr<TriangleBvh> bvh;

const Registrar build({"spatial.bvh_build_1M", "triangles",
                       [] {
                         bvh = std::make_unique<TriangleBvh>(torus_1M());
                         return double(bvh->size());
                       },
                       3},
                      [] { torus_1M(); });

// Rays from a camera's distance at the torus, as clicks would cast them; `cast` returns
// whether a ray hit.
template <class Cast>
double cast_rays(Cast&& cast) {
  Random random(36);
  size_t hits = 0;
  for (int ray = 0; ray < 100000; ++ray) {
    const double a = random.uniform(0, 2 * M_PI);
    const Vec3 origin(4 * std::cos(a), 4 * std::sin(a), 1.5);
    const double x = random.uniform(-1.4, 1.4), y = random.uniform(-1.4, 1.4);
    hits += cast(origin, (Vec3(x, y, 0) - origin).normalized());
  }
  return hits > 0 ? 100000.0 : 0.0;
}

const Registrar pick({"spatial.bvh_pick_1M", "rays",
                      [] {
                        if (!bvh) bvh = std::make_unique<TriangleBvh>(torus_1M());
                        return cast_rays([](const Vec3& o, const Vec3& d) {
                          return std::isfinite(bvh->raycast(o, d).distance);
                        });
                      },
                      3, [] { report_figure("triangles", double(bvh->size())); }},
                     [] { torus_1M(); });

std::unique_ptr<BspTree> bsp;

const Registrar bsp_build({"spatial.bsp_build_1M", "triangles",
                           [] {
                             bsp = std::make_unique<BspTree>(torus_1M(), BspTreeParams{});
                             return double(bsp->triangles().size());
                           },
                           3,
                           [] {
                             const BspTree::Stats s = bsp->stats();
                             report_figure("depth", double(s.depth));
                             report_figure("references_per_triangle",
                                           double(s.references) / double(bsp->triangles().size()));
                           }},
                          [] { torus_1M(); });

const Registrar bsp_rays({"spatial.bsp_pick_1M", "rays",
                          [] {
                            if (!bsp) bsp = std::make_unique<BspTree>(torus_1M(), BspTreeParams{});
                            return cast_rays([](const Vec3& o, const Vec3& d) {
                              return std::isfinite(bsp->raycast(o, d).t);
                            });
                          },
                          3},
                         [] { torus_1M(); });

// Points around the torus, near and far, as spatial.closest_point and distance measures ask.
template <class Closest>
double closest_points(Closest&& closest) {
  Random random(37);
  double sum = 0;
  for (int q = 0; q < 100000; ++q) {
    const double a = random.uniform(0, 2 * M_PI), r = random.uniform(0.5, 2.0);
    sum += closest(Vec3(r * std::cos(a), r * std::sin(a), random.uniform(-0.8, 0.8)));
  }
  return sum > 0 ? 100000.0 : 0.0;
}

const Registrar bvh_closest({"spatial.bvh_closest_1M", "queries",
                             [] {
                               if (!bvh) bvh = std::make_unique<TriangleBvh>(torus_1M());
                               return closest_points(
                                   [](const Vec3& p) { return bvh->closest(p).distance; });
                             },
                             3},
                            [] { torus_1M(); });

std::unique_ptr<ObbTree> obb;

const Registrar obb_build({"spatial.obb_build_1M", "triangles",
                           [] {
                             obb = std::make_unique<ObbTree>(torus_1M(), ObbTreeParams{});
                             return double(obb->size());
                           },
                           3},
                          [] { torus_1M(); });

const Registrar obb_closest({"spatial.obb_closest_1M", "queries",
                             [] {
                               if (!obb)
                                 obb = std::make_unique<ObbTree>(torus_1M(), ObbTreeParams{});
                               return closest_points([](const Vec3& p) {
                                 double d = 0;
                                 obb->closest(p, &d);
                                 return d;
                               });
                             },
                             3},
                            [] { torus_1M(); });

}  // namespace

}  // namespace polylab::bench
