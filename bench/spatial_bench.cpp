// Picking through the BVH on a million triangles, as the 3D view does (a click's ray cast in
// the core), and the build it needs first (at the first pick).
#include <cmath>
#include <memory>

#include "bench.h"
#include "core/geometry/random.h"
#include "core/samples/samples.h"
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

// Rays from a camera's distance at the torus, as clicks would cast them.
const Registrar pick({"spatial.bvh_pick_1M", "rays",
                      [] {
                        if (!bvh) bvh = std::make_unique<TriangleBvh>(torus_1M());
                        Random random(36);
                        size_t hits = 0;
                        for (int ray = 0; ray < 100000; ++ray) {
                          const double a = random.uniform(0, 2 * M_PI);
                          const Vec3 origin(4 * std::cos(a), 4 * std::sin(a), 1.5);
                          const double x = random.uniform(-1.4, 1.4), y = random.uniform(-1.4, 1.4);
                          const Vec3 direction = (Vec3(x, y, 0) - origin).normalized();
                          hits += std::isfinite(bvh->raycast(origin, direction).distance);
                        }
                        return hits > 0 ? 100000.0 : 0.0;
                      },
                      3, [] { report_figure("triangles", double(bvh->size())); }},
                     [] { torus_1M(); });

}  // namespace

}  // namespace polylab::bench
