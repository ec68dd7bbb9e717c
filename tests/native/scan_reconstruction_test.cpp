// Reconstruction from data like real scans: simulated single-view range scans (open, unevenly
// dense, noisy, normals estimated from the points), several merged around an object, and
// screened Poisson, level-set and RBF reconstruction of them. Distances are fractions of the
// true surface's bounding-box diagonal, measured both ways on 100k samples.
#include <gtest/gtest.h>

#include <cmath>

#include "core/measures/distance.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/point_cloud.h"
#include "core/pointcloud/range_scan.h"
#include "core/reconstruction/level_set.h"
#include "core/reconstruction/poisson_reconstruction.h"
#include "core/reconstruction/rbf_reconstruction.h"
#include "core/samples/samples.h"
#include "core/spatial/triangle_bvh.h"
#include "test_util.h"

using namespace polylab;

namespace {

// Scans of `surface` from the given directions (1.5 diagonals away), merged, with normals
// estimated by PCA and MST orientation, as a user's pipeline would have them.
Cloud scans_of(const HalfedgeMesh& surface, const std::vector<Vec3>& directions, int resolution,
               uint64_t seed = 3) {
  const BoundingBox box = bounding_box(surface);
  HalfedgeMesh merged;
  for (size_t i = 0; i < directions.size(); ++i) {
    RangeScanParams p;
    p.viewpoint = box.center() + 1.5 * box.diagonal() * directions[i].normalized();
    p.resolution = resolution;
    p.noise = 1e-3 * box.diagonal();
    p.seed = seed + i;
    const HalfedgeMesh scan = simulate_range_scan(surface, p, quiet);
    for (VertexId v : scan.vertices()) merged.new_vertex(scan.position(v));
  }
  Cloud c;
  c.points = checked_points(merged, 1, "test");
  const std::vector<Vec3> n = estimate_normals(merged, {}, quiet);
  for (VertexId v : merged.vertices()) c.normals.push_back(n[v.idx()]);
  return c;
}

// The four directions of a regular tetrahedron's corners: every side of an object is seen.
const std::vector<Vec3> kAround = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};

DistanceReport distance_to(const HalfedgeMesh& result, const HalfedgeMesh& truth) {
  return mesh_distance(result, truth, {100000, 1}, quiet);
}

void expect_closed_with_genus(const HalfedgeMesh& mesh, long expected_genus,
                              const std::string& what) {
  EXPECT_MESH_VALID(mesh);
  const Components c = connected_components(mesh);
  EXPECT_EQ(c.count, 1u) << what;
  EXPECT_TRUE(boundary_loops(mesh).empty()) << what;
  EXPECT_EQ(genus(mesh), expected_genus) << what;
}

}  // namespace

TEST(RangeScan, SeesTheFrontOfASphereAsAScannerWould) {
  const HalfedgeMesh sphere = make_icosphere(1.0, 6);
  RangeScanParams p;
  p.viewpoint = Vec3(0, 0, 5);
  p.resolution = 200;
  p.dropout = 0;
  RangeScanReport report;
  const HalfedgeMesh exact = simulate_range_scan(sphere, p, quiet, &report);
  ASSERT_GT(exact.n_vertices(), 5000u);
  EXPECT_EQ(exact.n_faces(), 0u);
  EXPECT_FALSE(exact.has_vertex_property("v:normal")) << "a scanner measures positions only";
  const double cos_limit = std::cos(p.max_incidence_deg * M_PI / 180);
  double nearest_z = -1e9, farthest_z = 1e9;
  for (VertexId v : exact.vertices()) {
    const Vec3 x = exact.position(v);
    EXPECT_NEAR(x.norm(), 1.0, 2e-3);  // on the (tessellated) sphere
    // Seen from the viewpoint, no more obliquely than the incidence limit.
    EXPECT_GT(x.normalized().dot((p.viewpoint - x).normalized()), cos_limit - 0.02);
    nearest_z = std::max(nearest_z, x.z());
    farthest_z = std::min(farthest_z, x.z());
  }
  EXPECT_GT(nearest_z, 0.99);
  EXPECT_GT(farthest_z, 0.0) << "the far side is not seen";
  EXPECT_GT(report.grazing, 0u);
  // Uneven density, as perspective scans have: more points per area facing the scanner.
  // Noise along the ray, and dropouts, at the rates asked for.
  p.noise = 0.01;
  p.dropout = 0.2;
  const HalfedgeMesh noisy = simulate_range_scan(sphere, p, quiet, &report);
  EXPECT_NEAR(double(report.dropped) / double(report.hits - report.grazing), 0.2, 0.02);
  // The range error: the distance from the viewpoint against the exact hit of the same ray
  // on the unit sphere (the icosphere is within 1e-4 of it).
  double sum2 = 0;
  for (VertexId v : noisy.vertices()) {
    const Vec3 ray = (noisy.position(v) - p.viewpoint).normalized();
    const double b = -p.viewpoint.dot(ray), c = p.viewpoint.squaredNorm() - 1;
    const double exact = b - std::sqrt(std::max(0.0, b * b - c));
    sum2 += std::pow((noisy.position(v) - p.viewpoint).norm() - exact, 2);
  }
  EXPECT_NEAR(std::sqrt(sum2 / double(noisy.n_vertices())), 0.01, 0.001);
  // The same seed gives the same scan.
  const HalfedgeMesh again = simulate_range_scan(sphere, p, quiet);
  ASSERT_EQ(again.n_vertices(), noisy.n_vertices());
  EXPECT_EQ(again.position(VertexId(100)), noisy.position(VertexId(100)));
  // A viewpoint inside the model is refused.
  p.viewpoint = Vec3(0, 0, 0.5);
  EXPECT_NE(error_of([&] { simulate_range_scan(sphere, p, quiet); }).find("inside"),
            std::string::npos);
}

TEST(PoissonReconstruction, SampledSurfacesComeBackClosedWithTheirTopology) {
  for (const char* name : {"sphere", "torus"}) {
    const HalfedgeMesh truth = make_sample(name);
    const HalfedgeMesh cloud = sample_surface(truth, {20000, false, 5});
    Cloud c{checked_points(cloud, 1, "test"), {}};
    const std::vector<Vec3> n = estimate_normals(cloud, {}, quiet);
    for (VertexId v : cloud.vertices()) c.normals.push_back(n[v.idx()]);
    PoissonReport report;
    const HalfedgeMesh mesh = reconstruct_poisson(c.points, c.normals, {}, quiet, &report);
    expect_closed_with_genus(mesh, std::string(name) == "torus" ? 1 : 0, name);
    EXPECT_EQ(report.non_manifold_repairs, 0u) << name;
    EXPECT_FALSE(report.flipped) << name;
    const DistanceReport d = distance_to(mesh, truth);
    EXPECT_LT(d.hausdorff / d.diagonal, 2.5e-3) << name;
    EXPECT_LT(d.rms / d.diagonal, 1e-3) << name;
    EXPECT_NEAR(enclosed_volume(mesh), enclosed_volume(truth), 0.01 * enclosed_volume(truth));
  }
}

TEST(PoissonReconstruction, TheOctreeIsAdaptiveAndTheExtractionCrackFree) {
  const HalfedgeMesh truth = make_bunny();
  const Cloud c = scans_of(truth, kAround, 160);
  PoissonReport report;
  const HalfedgeMesh mesh = reconstruct_poisson(c.points, c.normals, {}, quiet, &report);
  // Complete down to depth 5 only: the finest depth holds a few percent of its 256^3 nodes.
  ASSERT_EQ(report.active_per_depth.size(), 9u);
  EXPECT_EQ(report.active_per_depth[5], size_t(32 * 32 * 32));
  EXPECT_GT(report.active_per_depth[8], 1000u);
  EXPECT_LT(report.active_per_depth[8], size_t(0.05 * 256 * 256 * 256));
  // Leaves of several depths meet along the surface, and dual marching cubes joins them with
  // neither cracks nor repairs.
  expect_closed_with_genus(mesh, 0, "bunny");
  EXPECT_EQ(report.non_manifold_repairs, 0u);
  // Deeper octrees resolve more.
  PoissonParams shallow;
  shallow.depth = 6;
  const HalfedgeMesh coarse = reconstruct_poisson(c.points, c.normals, shallow, quiet);
  EXPECT_LT(coarse.n_faces() * 4, mesh.n_faces());
  EXPECT_GT(distance_to(coarse, truth).hausdorff, distance_to(mesh, truth).hausdorff);
}

TEST(PoissonReconstruction, InwardNormalsAreTurnedAround) {
  const HalfedgeMesh truth = make_sample("torus");
  const HalfedgeMesh cloud = sample_surface(truth, {10000, true, 2});
  std::vector<Vec3> points = checked_points(cloud, 1, "test"), inward;
  const auto n = cloud.get_vertex_property<Vec3>("v:normal");
  for (VertexId v : cloud.vertices()) inward.push_back(-n[v]);
  PoissonReport report;
  const HalfedgeMesh mesh = reconstruct_poisson(points, inward, {}, quiet, &report);
  EXPECT_TRUE(report.flipped);
  expect_closed_with_genus(mesh, 1, "torus from inward normals");
  EXPECT_GT(enclosed_volume(mesh), 0.98 * enclosed_volume(truth));
}

TEST(ScanReconstruction, OneScanGivesOneComponentWithEachMethod) {
  // The samples are what a user would drop on the page: one view each, no normals.
  for (const char* name : {"scan-bunny", "scan-torus"}) {
    const HalfedgeMesh scan = make_sample(name);
    Cloud c{checked_points(scan, 1, "test"), {}};
    const std::vector<Vec3> n = estimate_normals(scan, {}, quiet);
    for (VertexId v : scan.vertices()) c.normals.push_back(n[v.idx()]);
    const long g = std::string(name) == "scan-torus" ? 1 : 0;
    expect_closed_with_genus(reconstruct_poisson(c.points, c.normals, {}, quiet), g,
                             std::string(name) + " Poisson");
    expect_closed_with_genus(reconstruct_level_set(c.points, c.normals, {}, quiet), g,
                             std::string(name) + " level set");
    expect_closed_with_genus(reconstruct_rbf(c.points, c.normals, {}, quiet), g,
                             std::string(name) + " RBF");
  }
}

TEST(ScanReconstruction, ScansMergedAroundAnObjectGiveItsSurfaceWithinHalfAPercent) {
  struct Case {
    const char* name;
    HalfedgeMesh truth;
    long genus;
  };
  Case cases[] = {{"bunny", make_bunny(), 0}, {"torus", make_sample("torus"), 1}};
  for (Case& k : cases) {
    const Cloud c = scans_of(k.truth, kAround, 260);
    const std::string what = std::string(k.name) + " from 4 scans";
    const HalfedgeMesh poisson = reconstruct_poisson(c.points, c.normals, {}, quiet);
    expect_closed_with_genus(poisson, k.genus, what + ", Poisson");
    const DistanceReport d = distance_to(poisson, k.truth);
    EXPECT_LT(d.hausdorff / d.diagonal, 5e-3) << what << ", Poisson";
    // The grid methods are bound by their grid: at 128 cells the torus's cell is 0.72% of its
    // diagonal. Within about a cell.
    const HalfedgeMesh level_set = reconstruct_level_set(c.points, c.normals, {}, quiet);
    expect_closed_with_genus(level_set, k.genus, what + ", level set");
    const DistanceReport l = distance_to(level_set, k.truth);
    EXPECT_LT(l.hausdorff / l.diagonal, 1e-2) << what << ", level set";
  }
  // RBF on the bunny (it costs most).
  const Cloud c = scans_of(cases[0].truth, kAround, 260);
  const HalfedgeMesh rbf = reconstruct_rbf(c.points, c.normals, {}, quiet);
  expect_closed_with_genus(rbf, 0, "bunny from 4 scans, RBF");
  const DistanceReport d = distance_to(rbf, cases[0].truth);
  EXPECT_LT(d.hausdorff / d.diagonal, 1e-2);
}

TEST(ScanReconstruction, DensityTrimKeepsASingleScanOnTheSurface) {
  const HalfedgeMesh truth = make_bunny();
  const HalfedgeMesh scan = make_sample("scan-bunny");
  Cloud c{checked_points(scan, 1, "test"), {}};
  const std::vector<Vec3> n = estimate_normals(scan, {}, quiet);
  for (VertexId v : scan.vertices()) c.normals.push_back(n[v.idx()]);
  // Closed, the surface invents the far side: far from the true one.
  const HalfedgeMesh closed = reconstruct_poisson(c.points, c.normals, {}, quiet);
  const DistanceReport far = distance_to(closed, truth);
  EXPECT_GT(far.forward.max / far.diagonal, 0.05);
  // Trimmed where the sampling is thinner than the points' 5% quantile: open, and within 1%.
  PoissonParams trim;
  trim.density_trim = 0.05;
  PoissonReport report;
  const HalfedgeMesh open = reconstruct_poisson(c.points, c.normals, trim, quiet, &report);
  EXPECT_GT(report.trimmed_faces, closed.n_faces() / 10);
  EXPECT_FALSE(boundary_loops(open).empty());
  EXPECT_MESH_VALID(open);
  const DistanceReport near = distance_to(open, truth);
  EXPECT_LT(near.forward.max / near.diagonal, 0.01);
  // ...and it still covers what the scanner saw, but for its sparsest few percent (at grazing
  // angles), which the quantile lets go.
  const TriangleBvh covered(open);
  size_t near_points = 0, counted = 0;
  for (size_t i = 0; i < c.points.size(); i += 7, ++counted)
    near_points += covered.closest(c.points[i]).distance < 5e-3 * far.diagonal;
  EXPECT_GT(double(near_points), 0.9 * double(counted));
}

namespace {}  // namespace

TEST(ReconstructionOperations, TellASingleScanFromAClosedCloudAndEstimateNormals) {
  Model scan{make_sample("scan-bunny"), {}};
  const OpResult r = run_op(scan, "recon.poisson", {{"depth", "6"}});
  EXPECT_TRUE(r.figures["normals_estimated"].get<bool>());
  EXPECT_TRUE(r.figures["open_scan"].get<bool>());
  EXPECT_NE(r.figures["advice"].get<std::string>().find("density_trim"), std::string::npos);
  EXPECT_EQ(r.figures["components"].get<size_t>(), 1u);
  EXPECT_EQ(r.figures["boundary_loops"].get<size_t>(), 0u);
  for (const char* stage :
       {"seconds_octree", "seconds_system", "seconds_solve", "seconds_extraction"})
    EXPECT_TRUE(r.figures.contains(stage)) << stage;
  // With trimming asked for, no advice; the surface is open.
  Model trimmed{make_sample("scan-bunny"), {}};
  const OpResult t = run_op(trimmed, "recon.poisson", {{"depth", "6"}, {"density_trim", "0.05"}});
  EXPECT_FALSE(t.figures.contains("advice"));
  EXPECT_GT(t.figures["boundary_loops"].get<size_t>(), 0u);
  // A closed cloud is not a single scan; its own normals are used.
  Model closed{sample_surface(make_bunny(), {5000, true, 1}), {}};
  const OpResult c = run_op(closed, "recon.level_set", {{"resolution", "48"}});
  EXPECT_FALSE(c.figures["open_scan"].get<bool>());
  EXPECT_FALSE(c.figures["normals_estimated"].get<bool>());
  // crop_to_points opens the others' surfaces the same way.
  Model cropped{make_sample("scan-torus"), {}};
  const OpResult k =
      run_op(cropped, "iso.marching_cubes", {{"resolution", "48"}, {"crop_to_points", "true"}});
  EXPECT_GT(k.figures["cropped_faces"].get<size_t>(), 0u);
  EXPECT_GT(k.figures["boundary_loops"].get<size_t>(), 0u);
}

TEST(ReconstructionOperations, BadCloudsGetAMessageAndKeepTheModel) {
  auto refused = [&](HalfedgeMesh cloud, const std::string& op, const std::string& message) {
    Model model{std::move(cloud), {}};
    const size_t before = model.mesh.n_vertices();
    const std::string error = error_of([&] { run_op(model, op); });
    EXPECT_NE(error.find(message), std::string::npos) << op << ": " << error;
    EXPECT_EQ(model.mesh.n_vertices(), before);
    EXPECT_EQ(model.mesh.n_faces(), 0u);
  };
  HalfedgeMesh flat;
  for (int i = 0; i < 400; ++i) flat.new_vertex(Vec3(i % 20, i / 20, 0.0));
  HalfedgeMesh with_nan = make_sample("scan-torus");
  with_nan.position(VertexId(17)) = Vec3(0, NAN, 0);
  HalfedgeMesh zero_normals = make_sample("scan-torus");
  zero_normals.add_vertex_property<Vec3>("v:normal", Vec3::Zero());
  HalfedgeMesh few;
  for (int i = 0; i < 6; ++i) few.new_vertex(Vec3(i, i * i, i * i * i));
  for (const char* op : {"recon.poisson", "recon.level_set", "recon.rbf", "iso.marching_cubes"}) {
    refused(flat, op, "all lie on one plane");
    refused(with_nan, op, "not finite");
    refused(zero_normals, op, "every normal of this model is zero");
    refused(few, op, "at least 10 points");
  }
}
