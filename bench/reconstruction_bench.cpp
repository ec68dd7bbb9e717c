// Reconstruction benchmarks on the inputs real users bring: the vertices of a scanned model
// (the npm package bunny) with PCA normals, and four simulated range scans of it merged (40k
// points, noisy, uneven, normals estimated from the points), through screened Poisson, RBF
// and the level set. Each reports the result's topology and its distance to the true surface.
#include "bench.h"
#include "core/measures/distance.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"
#include "core/pointcloud/range_scan.h"
#include "core/reconstruction/level_set.h"
#include "core/reconstruction/poisson_reconstruction.h"
#include "core/reconstruction/rbf_reconstruction.h"
#include "core/repair/components.h"
#include "core/samples/samples.h"

namespace polylab::bench {

namespace {

Progress quiet;

struct Input {
  HalfedgeMesh surface = make_bunny();
  std::vector<Vec3> points, normals;
};

Input with_normals(const HalfedgeMesh& cloud) {
  Input in;
  in.points = checked_points(cloud, 1, "bench");
  const std::vector<Vec3> n = estimate_normals(cloud, {}, quiet);
  for (VertexId v : cloud.vertices()) in.normals.push_back(n[v.idx()]);
  return in;
}

// The model's own vertices as a point cloud (1,839 points), normals by PCA and MST.
const Input& vertices() {
  static const Input in = [] {
    HalfedgeMesh cloud;
    const HalfedgeMesh bunny = make_bunny();
    for (VertexId v : bunny.vertices()) cloud.new_vertex(bunny.position(v));
    return with_normals(cloud);
  }();
  return in;
}

// Four single-view scans from the corners of a tetrahedron, merged: about 40k points.
const Input& four_scans() {
  static const Input in = [] {
    const HalfedgeMesh bunny = make_bunny();
    const BoundingBox box = bounding_box(bunny);
    HalfedgeMesh merged;
    const Vec3 directions[4] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    for (int i = 0; i < 4; ++i) {
      RangeScanParams p;
      p.viewpoint = box.center() + 1.5 * box.diagonal() * directions[i].normalized();
      p.resolution = 235;
      p.noise = 1e-3 * box.diagonal();
      p.seed = uint64_t(20 + i);
      const HalfedgeMesh scan = simulate_range_scan(bunny, p, quiet);
      for (VertexId v : scan.vertices()) merged.new_vertex(scan.position(v));
    }
    return with_normals(merged);
  }();
  return in;
}

HalfedgeMesh result;
// Measured as the operations deliver it: components of less than 1% of the largest's area
// (bubbles a cell wide) dropped, as min_component_ratio does by default.
void report_result(const Input& in) {
  remove_small_components(result, 0.01);
  const DistanceReport d = mesh_distance(result, in.surface, {200000, 1}, quiet);
  const Components c = connected_components(result);
  report_figure("points", double(in.points.size()));
  report_figure("faces", double(result.n_faces()));
  report_figure("components", double(c.count));
  report_figure("genus", double(genus(result)));
  report_figure("boundary_loops", double(boundary_loops(result).size()));
  report_figure("hausdorff_ratio", d.hausdorff / d.diagonal);
  report_figure("original_to_result_ratio", d.backward.max / d.diagonal);
  report_figure("rms_ratio", d.rms / d.diagonal);
}

void poisson_case(const char* name, const Input& (*input)(), int repeats) {
  const Registrar registrar(
      Case{name, "points",
           [input] {
             result = reconstruct_poisson(input().points, input().normals, {}, quiet);
             return double(input().points.size());
           },
           repeats, [input] { report_result(input()); }, nullptr, [input] { input(); }});
}

const bool registered = [] {
  poisson_case("recon.poisson_model_vertices", vertices, 5);
  poisson_case("recon.poisson_4_scans_40k", four_scans, 3);
  return true;
}();

const Registrar rbf({"recon.rbf_4_scans_40k", "points",
                     [] {
                       result =
                           reconstruct_rbf(four_scans().points, four_scans().normals, {}, quiet);
                       return double(four_scans().points.size());
                     },
                     1, [] { report_result(four_scans()); }, nullptr, [] { four_scans(); }});
const Registrar level_set({"recon.level_set_4_scans_40k", "points",
                           [] {
                             result = reconstruct_level_set(four_scans().points,
                                                            four_scans().normals, {}, quiet);
                             return double(four_scans().points.size());
                           },
                           1, [] { report_result(four_scans()); }, nullptr, [] { four_scans(); }});
const Registrar rbf_vertices({"recon.rbf_model_vertices", "points",
                              [] {
                                result = reconstruct_rbf(vertices().points, vertices().normals, {},
                                                         quiet);
                                return double(vertices().points.size());
                              },
                              3, [] { report_result(vertices()); }, nullptr, [] { vertices(); }});
const Registrar level_set_vertices({"recon.level_set_model_vertices", "points",
                                    [] {
                                      result = reconstruct_level_set(vertices().points,
                                                                     vertices().normals, {}, quiet);
                                      return double(vertices().points.size());
                                    },
                                    3, [] { report_result(vertices()); }, nullptr,
                                    [] { vertices(); }});

}  // namespace
}  // namespace polylab::bench
