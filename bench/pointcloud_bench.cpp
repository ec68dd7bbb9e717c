// Point cloud benchmarks: neighbour search on a million points, normal estimation, marching
// cubes on 256^3 (the reconstructions are in reconstruction_bench.cpp).
#include <cmath>

#include "bench.h"
#include "core/geometry/random.h"
#include "core/isosurface/analytic_fields.h"
#include "core/isosurface/marching_cubes.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"
#include "core/samples/samples.h"
#include "core/spatial/point_kdtree.h"
#include "core/spatial/point_tree.h"

namespace polylab::bench {

namespace {

Progress quiet;

const std::vector<Vec3>& million_points() {
  static const std::vector<Vec3> points = [] {
    Random rng(11);
    std::vector<Vec3> p(1000000);
    for (Vec3& x : p) {
      // One statement each: GCC and Clang evaluate a constructor's arguments in other orders.
      const double a = rng.uniform(), b = rng.uniform(), c = rng.uniform();
      x = Vec3(a, b, c);
    }
    return p;
  }();
  return points;
}

// Build plus 1M queries in random order (each one a cold walk down the tree), and build plus
// the 8 neighbours of every point (queries in the tree's own order, as normals and outlier
// removal make them).
const Registrar knn({"spatial.knn8_1M_random_order", "queries",
                     [] {
                       const PointKdTree tree(million_points());
                       uint32_t index[8];
                       double d[8];
                       double sum = 0;
                       for (const Vec3& q : million_points()) {
                         tree.knn(q, 8, index, d);
                         sum += d[7];
                       }
                       return sum > 0 ? double(million_points().size()) : 0.0;
                     },
                     3},
                    [] { million_points(); });
// The same build and queries through the trees a user sees (core/spatial/point_tree.h), beside
// nanoflann's above in the same run.
double point_tree_knn(PointTreeKind kind) {
  PointTreeParams params;
  params.kind = kind;
  const PointTree tree(million_points(), params);
  double sum = 0;
  for (const Vec3& q : million_points()) sum += double(tree.knn(q, 8).back());
  return sum > 0 ? double(million_points().size()) : 0.0;
}
const Registrar kd_knn({"spatial.kdtree_knn8_1M_random_order", "queries",
                        [] { return point_tree_knn(PointTreeKind::KdTree); }, 3},
                       [] { million_points(); });
const Registrar octree_knn({"spatial.octree_knn8_1M_random_order", "queries",
                            [] { return point_tree_knn(PointTreeKind::Octree); }, 3},
                           [] { million_points(); });

const Registrar self_knn_case({"spatial.self_knn8_1M", "queries",
                               [] {
                                 const PointKdTree tree(million_points());
                                 const std::vector<uint32_t> neighbours = self_knn(tree, 8);
                                 return double(neighbours.size() / 8);
                               },
                               3},
                              [] { million_points(); });

HalfedgeMesh sampled(const HalfedgeMesh& surface, size_t count, bool normals) {
  SurfaceSampleParams p;
  p.count = count;
  p.with_normals = normals;
  return sample_surface(surface, p);
}

const HalfedgeMesh& cloud_200k() {
  static const HalfedgeMesh cloud = sampled(make_torus(1.0, 0.4, 384, 192), 200000, false);
  return cloud;
}

const Registrar normals({"points.normals_200k", "points",
                         [] {
                           estimate_normals(cloud_200k(), {}, quiet);
                           return double(cloud_200k().n_vertices());
                         },
                         3},
                        [] { cloud_200k(); });

ScalarGrid gyroid_grid;
HalfedgeMesh extracted;
const Registrar marching({"iso.marching_cubes_256", "cells",
                          [] {
                            extracted = marching_cubes(gyroid_grid, {}, quiet);
                            return double(gyroid_grid.nx - 1) * (gyroid_grid.ny - 1) *
                                   (gyroid_grid.nz - 1);
                          },
                          5, [] { report_figure("triangles", double(extracted.n_faces())); },
                          [] {
                            if (!gyroid_grid.values.empty()) return;
                            const AnalyticField& f = analytic_field("gyroid");
                            gyroid_grid = grid_over(f.box, 256, 0);
                            sample_field(gyroid_grid, f.value, quiet);
                          }});

}  // namespace
}  // namespace polylab::bench
