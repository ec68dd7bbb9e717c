// Isosurfaces and reconstruction: marching cubes and dual contouring of known fields, and
// meshes rebuilt from points sampled off known surfaces.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "core/isosurface/analytic_fields.h"
#include "core/isosurface/cube_contours.h"
#include "core/isosurface/dual_contouring.h"
#include "core/isosurface/dual_marching_cubes.h"
#include "core/isosurface/marching_cubes.h"
#include "core/measures/distance.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/parallel/parallel_for.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/level_set.h"
#include "core/reconstruction/rbf_reconstruction.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

HalfedgeMesh extract(const std::string& field, int resolution) {
  const AnalyticField& f = analytic_field(field);
  ScalarGrid grid = grid_over(f.box, resolution, 1);
  Progress progress;
  sample_field(grid, f.value, progress);
  return marching_cubes(grid, {}, progress);
}

void expect_closed_manifold(const HalfedgeMesh& mesh, const std::string& what) {
  EXPECT_MESH_VALID(mesh);
  EXPECT_TRUE(boundary_loops(mesh).empty()) << what;
  for (VertexId v : mesh.vertices()) {
    if (!mesh.is_manifold(v)) {
      ADD_FAILURE() << what << ": vertex " << v.idx() << " is not manifold";
      break;
    }
  }
}

struct Sampled {
  HalfedgeMesh surface;
  std::vector<Vec3> points, normals;
};

Sampled sampled(HalfedgeMesh surface, size_t count) {
  SurfaceSampleParams params;
  params.count = count;
  const HalfedgeMesh cloud = sample_surface(surface, params);
  Sampled s{std::move(surface), checked_points(cloud, 1, "test"), {}};
  const auto n = cloud.get_vertex_property<Vec3>("v:normal");
  for (VertexId v : cloud.vertices()) s.normals.push_back(n[v]);
  return s;
}

double hausdorff_ratio(const HalfedgeMesh& result, const HalfedgeMesh& surface) {
  Progress progress;
  const DistanceReport d = mesh_distance(result, surface, {50000, 1}, progress);
  return d.hausdorff / d.diagonal;
}

}  // namespace

TEST(MarchingCubes, AnalyticFieldsGiveClosedManifoldsOfTheRightTopology) {
  const HalfedgeMesh sphere = extract("sphere", 48);
  expect_closed_manifold(sphere, "sphere");
  EXPECT_EQ(euler_characteristic(sphere), 2);
  EXPECT_NEAR(enclosed_volume(sphere), 4 * M_PI / 3, 0.01 * 4 * M_PI / 3);
  const HalfedgeMesh torus = extract("torus", 48);
  expect_closed_manifold(torus, "torus");
  EXPECT_EQ(euler_characteristic(torus), 0);
  EXPECT_NEAR(enclosed_volume(torus), 2 * M_PI * M_PI * 0.4 * 0.4, 0.02 * 2 * M_PI * M_PI * 0.16);
  // Two balls touching at one point: the grid sees two closed spheres.
  const HalfedgeMesh two = extract("two_spheres", 64);
  expect_closed_manifold(two, "two spheres");
  EXPECT_EQ(connected_components(two).count, 2u);
  EXPECT_EQ(euler_characteristic(two), 4);
  // A gyroid ball: many tunnels, closed and manifold at two resolutions.
  const HalfedgeMesh gyroid = extract("gyroid", 96), finer = extract("gyroid", 128);
  expect_closed_manifold(gyroid, "gyroid");
  expect_closed_manifold(finer, "finer gyroid");
  // Where the sheet meets the capping ball at a grazing angle, small pieces come and go with
  // the resolution (4 components of total genus 13 at 96 cells, 16 of genus 16 at 128); both
  // are closed orientable surfaces with many tunnels.
  for (const HalfedgeMesh* m : {&gyroid, &finer}) {
    EXPECT_EQ(euler_characteristic(*m) % 2, 0);
    EXPECT_LE(euler_characteristic(*m), 0);
    EXPECT_GE(genus(*m), 10);
  }
}

TEST(MarchingCubes, TheAsymptoticDeciderJoinsDiagonalCornersBelowTheSaddle) {
  // Two diagonal corners of one face inside (-1), its other two at `other`, the rest of the
  // cube at 1: the saddle of the face's bilinear interpolant, (1 - other^2) / (-2 - 2 other),
  // is below the level for other < 1, where the corners join across the face in one loop;
  // above it they stay two corner triangles.
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  for (const auto& q : faces)
    for (const float other : {0.5f, 2.0f}) {
      float v[8];
      std::fill(v, v + 8, 1.0f);
      v[q[0]] = v[q[2]] = -1;
      v[q[1]] = v[q[3]] = other;
      const CubeContour& c = cube_contour(v, (1 << q[0]) | (1 << q[2]));
      EXPECT_EQ(int(c.loops), other < 1 ? 1 : 2) << "face " << q[0] << q[1] << q[2] << q[3];
    }
}

TEST(MarchingCubes, SaddleFacesNeverCrack) {
  // Random fields make ambiguous faces everywhere: the asymptotic decider keeps both sides
  // of every face in agreement, so the result is still closed and manifold.
  ScalarGrid grid = grid_over(
      [] {
        BoundingBox b;
        b.min = Vec3::Zero();
        b.max = Vec3::Ones();
        return b;
      }(),
      24, 0);
  uint64_t state = 12345;
  for (float& v : grid.values) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    v = float(double(state >> 11) / double(1ull << 53) - 0.5);
  }
  // Outside the box everything is positive: close the border.
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i == grid.nx - 1 || j == grid.ny - 1 || k == grid.nz - 1)
          grid.values[grid.index(i, j, k)] = 1;
  Progress progress;
  const HalfedgeMesh mesh = marching_cubes(grid, {}, progress);
  EXPECT_GT(mesh.n_faces(), 10000u);
  expect_closed_manifold(mesh, "random field");
}

// Marching cubes runs in bands of slabs on all threads and welds them in order: the result is
// the one pass's (a trace runs as one band), vertex for vertex and face for face, on one, two or
// three threads; also on a random field where cells are skipped at the bands' seams for an
// unknown corner below (a seam vertex that only the band above makes).
TEST(MarchingCubes, BandsOnAnyThreadsGiveTheOnePassResultExactly) {
  BoundingBox unit;
  unit.min = Vec3::Zero();
  unit.max = Vec3::Ones();
  ScalarGrid noisy = grid_over(unit, 40, 0);
  uint64_t state = 777;
  for (float& v : noisy.values) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double u = double(state >> 11) / double(1ull << 53);
    v = u < 0.03 ? std::numeric_limits<float>::quiet_NaN() : float(u - 0.5);
  }
  const AnalyticField& gyroid = analytic_field("gyroid");
  ScalarGrid smooth = grid_over(gyroid.box, 48, 0);
  Progress progress;
  sample_field(smooth, gyroid.value, progress);
  MarchingCubesParams one_pass;
  one_pass.on_slab = [](int, const std::vector<std::array<int, 3>>&, size_t) {};
  for (const ScalarGrid* grid : {&noisy, &smooth}) {
    const PolygonSoup want = to_soup(marching_cubes(*grid, one_pass, progress));
    ASSERT_GT(want.num_faces(), 5000u);
    for (size_t threads : {1, 2, 3}) {
      set_thread_count(threads);
      const PolygonSoup got = to_soup(marching_cubes(*grid, {}, progress));
      ASSERT_EQ(got.positions.size(), want.positions.size()) << threads;
      for (size_t v = 0; v < want.positions.size(); ++v)
        ASSERT_EQ(got.positions[v], want.positions[v]) << "vertex " << v << ", " << threads;
      EXPECT_EQ(got.face_offsets, want.face_offsets) << threads;
      EXPECT_EQ(got.face_vertices, want.face_vertices) << threads;
    }
    set_thread_count(0);
  }
}

// Unknown nodes (NaN, outside a narrow band) are never interpolated: cells touching one are
// skipped by both extractors, so half a sphere's grid unknown gives an open hemisphere of
// finite vertices on the known side.
TEST(MarchingCubes, CellsTouchingUnknownNodesAreSkipped) {
  const AnalyticField& f = analytic_field("sphere");
  ScalarGrid grid = grid_over(f.box, 32, 1);
  Progress progress;
  sample_field(grid, f.value, progress);
  const int known = grid.nx / 2;  // nodes with i > known are unknown
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = known + 1; i < grid.nx; ++i)
        grid.values[grid.index(i, j, k)] = std::numeric_limits<float>::quiet_NaN();
  const double last_known_x = grid.node(known, 0, 0).x();
  DualContouringReport report;
  for (const HalfedgeMesh& mesh :
       {marching_cubes(grid, {}, progress), dual_contouring(grid, {}, progress, &report)}) {
    EXPECT_GT(mesh.n_faces(), 500u);
    EXPECT_GE(boundary_loops(mesh).size(), 1u);
    for (const Vec3& p : mesh.positions()) {
      ASSERT_TRUE(p.allFinite());
      EXPECT_LE(p.x(), last_known_x + 1e-12);
    }
  }
}

TEST(DualContouring, TwoSheetsInOneCellStayApart) {
  // A spherical shell little more than a cell thick: its inner and outer sheets cross the same
  // cells.
  // One vertex per cell would pinch them together; one per piece of the cell's contour keeps
  // two closed spheres.
  BoundingBox box;
  box.min = -Vec3::Ones();
  box.max = Vec3::Ones();
  ScalarGrid grid = grid_over(box, 40, 1);
  const double half_thickness = 0.6 * grid.cell;
  Progress progress;
  sample_field(
      grid, [&](const Vec3& x) { return std::abs(x.norm() - 0.7) - half_thickness; }, progress);
  DualContouringReport report;
  const HalfedgeMesh mesh = dual_contouring(grid, {}, progress, &report);
  EXPECT_EQ(report.non_manifold_repairs, 0u);
  expect_closed_manifold(mesh, "thin shell");
  EXPECT_EQ(connected_components(mesh).count, 2u);
  EXPECT_EQ(euler_characteristic(mesh), 4);
}

TEST(DualContouring, KeepsTheCornersOfACube) {
  // The max-norm cube |p|_inf = 0.6: marching cubes bevels its corners, dual contouring keeps
  // them.
  BoundingBox box;
  box.min = Vec3::Constant(-1);
  box.max = Vec3::Constant(1);
  ScalarGrid grid = grid_over(box, 31, 1);
  Progress progress;
  sample_field(
      grid, [](const Vec3& p) { return p.cwiseAbs().maxCoeff() - 0.6; }, progress);
  auto corner_error = [](const HalfedgeMesh& m) {
    double worst = 0;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner(c & 1 ? 0.6 : -0.6, c & 2 ? 0.6 : -0.6, c & 4 ? 0.6 : -0.6);
      double best = INFINITY;
      for (VertexId v : m.vertices()) best = std::min(best, (m.position(v) - corner).norm());
      worst = std::max(worst, best);
    }
    return worst;
  };
  DualContouringReport report;
  const HalfedgeMesh dc = dual_contouring(grid, {}, progress, &report);
  const HalfedgeMesh mc = marching_cubes(grid, {}, progress);
  // The grid's finite-difference normals blur the kink, so the corner is not exact; it is
  // still far closer than marching cubes' bevel.
  const double dc_error = corner_error(dc), mc_error = corner_error(mc);
  EXPECT_LT(dc_error, 0.3 * grid.cell);
  EXPECT_LT(dc_error, 0.5 * mc_error);
  RecordProperty("corner_error_dc", std::to_string(dc_error));
  RecordProperty("corner_error_mc", std::to_string(mc_error));
  EXPECT_EQ(report.non_manifold_repairs, 0u);
  expect_closed_manifold(dc, "dual contouring");
  EXPECT_NEAR(enclosed_volume(dc), 1.2 * 1.2 * 1.2, 0.01);
  EXPECT_GT(std::abs(enclosed_volume(mc) - 1.2 * 1.2 * 1.2),
            std::abs(enclosed_volume(dc) - 1.2 * 1.2 * 1.2));
}

TEST(Reconstruction, RbfAndLevelSetRebuildSampledSurfaces) {
  struct Case {
    const char* name;
    HalfedgeMesh surface;
    long genus;
  };
  Case cases[] = {{"sphere", make_icosphere(1.0, 5), 0},
                  {"torus", make_torus(1.0, 0.4, 192, 96), 1},
                  {"bunny", make_bunny(), 0}};
  Progress progress;
  for (Case& c : cases) {
    const Sampled s = sampled(std::move(c.surface), 20000);
    const HalfedgeMesh rbf = reconstruct_rbf(s.points, s.normals, {}, progress);
    const HalfedgeMesh level_set = reconstruct_level_set(s.points, s.normals, {}, progress);
    for (const auto& [method, mesh] :
         {std::pair<const char*, const HalfedgeMesh*>{"rbf", &rbf}, {"level set", &level_set}}) {
      const std::string what = std::string(c.name) + " " + method;
      expect_closed_manifold(*mesh, what);
      EXPECT_EQ(connected_components(*mesh).count, 1u) << what;
      EXPECT_EQ(genus(*mesh), c.genus) << what;
      const double h = hausdorff_ratio(*mesh, s.surface);
      EXPECT_LT(h, 0.01) << what;
      RecordProperty(
          c.name + std::string("_") + (method[0] == 'r' ? "rbf" : "level_set") + "_hausdorff",
          std::to_string(h));
    }
  }
}

TEST(Reconstruction, SmallCloudsUseOneGreedyGlobalFit) {
  const Sampled s = sampled(make_icosphere(1.0, 4), 1500);
  Progress progress;
  RbfReport report;
  RbfParams params;
  params.resolution = 64;
  params.tolerance = 1e-5 * 2 * std::sqrt(3.0);
  const HalfedgeMesh mesh = reconstruct_rbf(s.points, s.normals, params, progress, &report);
  EXPECT_EQ(report.local_fits, 0u);
  EXPECT_GT(report.fits, 1) << "the greedy reduction refits";
  EXPECT_LT(report.centres, report.constraints);
  expect_closed_manifold(mesh, "global rbf");
  EXPECT_LT(hausdorff_ratio(mesh, s.surface), 0.01);
}

TEST(Reconstruction, OpenCloudsCloseAndTinyOnesGetClearErrors) {
  // A hemisphere of points encloses nothing by itself: the band around it is open, and the
  // level set starts from the Poisson surface that closes it instead of refusing it.
  Sampled s = sampled(make_icosphere(1.0, 4), 5000);
  std::vector<Vec3> points, normals;
  for (size_t i = 0; i < s.points.size(); ++i)
    if (s.points[i].z() > 0) {
      points.push_back(s.points[i]);
      normals.push_back(s.normals[i]);
    }
  Progress progress;
  const HalfedgeMesh closed = reconstruct_level_set(points, normals, {}, progress);
  expect_closed_manifold(closed, "hemisphere");
  EXPECT_EQ(connected_components(closed).count, 1u);
  EXPECT_EQ(euler_characteristic(closed), 2);
  // On the data it follows the points: the dome's top stays on the sphere.
  double top = -1;
  for (VertexId v : closed.vertices()) top = std::max(top, closed.position(v).z());
  EXPECT_NEAR(top, 1.0, 0.02);
  points.resize(5);
  normals.resize(5);
  EXPECT_NE(error_of([&] { reconstruct_rbf(points, normals, {}, progress); }).find("at least 10"),
            std::string::npos);
  // Operations: a cloud becomes a mesh; a failure leaves the cloud.
  Model cloud{make_sample("points-torus"), {}};
  const Operation& op = registry().get("recon.level_set");
  const OpResult r =
      run_operation(cloud, op, op.parse(nlohmann::json{{"resolution", 64}}), progress);
  EXPECT_EQ(r.figures["genus"], 1);
  EXPECT_EQ(r.figures["boundary_loops"], 0);
  EXPECT_GT(cloud.mesh.n_faces(), 1000u);
  HalfedgeMesh tiny;
  auto n = tiny.add_vertex_property<Vec3>("v:normal");
  for (size_t i = 0; i < points.size(); ++i) n[tiny.new_vertex(points[i])] = normals[i];
  Model few{tiny, {}};
  EXPECT_NE(error_of([&] {
              run_operation(few, op, op.parse(nlohmann::json::object()), progress);
            }).find("at least 10 points"),
            std::string::npos);
  EXPECT_EQ(few.mesh.n_vertices(), 5u);
  EXPECT_EQ(few.mesh.n_faces(), 0u);
}

namespace {

// An octree over the unit cube refined to `depth` where `refine` says so, with `field` at the
// centre of every leaf.
LeafOctree adaptive_octree(int depth, const std::function<bool(const Vec3&, double)>& refine,
                           const std::function<double(const Vec3&)>& field) {
  LeafOctree tree;
  tree.first_child.resize(size_t(depth) + 1);
  tree.value.resize(size_t(depth) + 1);
  std::vector<std::array<int, 3>> here = {{0, 0, 0}}, next;
  for (int d = 0; d <= depth; ++d) {
    next.clear();
    const double w = 1.0 / double(1 << d);
    for (const auto& c : here) {
      const Vec3 centre = w * Vec3(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5);
      if (d < depth && refine(centre, w)) {
        tree.first_child[size_t(d)].push_back(uint32_t(next.size()));
        tree.value[size_t(d)].push_back(NAN);
        for (int k = 0; k < 8; ++k)
          next.push_back({2 * c[0] + (k & 1), 2 * c[1] + ((k >> 1) & 1), 2 * c[2] + (k >> 2)});
      } else {
        tree.first_child[size_t(d)].push_back(kOctreeLeaf);
        tree.value[size_t(d)].push_back(float(field(centre)));
      }
    }
    here.swap(next);
  }
  return tree;
}

}  // namespace

TEST(DualMarchingCubes, AdaptiveOctreesGiveClosedManifoldsWithoutCracks) {
  const Vec3 centre(0.5, 0.5, 0.5);
  auto sphere = [&](const Vec3& x) { return (x - centre).norm() - 0.3; };
  // Fine near the surface only, so leaves of five depths meet along it.
  const LeafOctree tree = adaptive_octree(
      7, [&](const Vec3& x, double w) { return std::abs(sphere(x)) < 1.8 * w; }, sphere);
  Progress progress;
  DualMarchingCubesReport report;
  const HalfedgeMesh mesh = dual_marching_cubes(tree, progress, &report);
  expect_closed_manifold(mesh, "adaptive sphere");
  EXPECT_TRUE(report.build.manifold());
  EXPECT_EQ(euler_characteristic(mesh), 2);
  EXPECT_NEAR(enclosed_volume(mesh), 4 * M_PI / 3 * 0.027, 0.01 * 4 * M_PI / 3 * 0.027);
  for (VertexId v : mesh.vertices()) EXPECT_NEAR(sphere(mesh.position(v)), 0, 2e-3);

  // Depth changes across the surface itself: refined on one side of a plane only, so the
  // torus crosses from leaves of depth 6 to leaves of depth 3 and back.
  auto torus = [&](const Vec3& x) {
    const Vec3 p = x - centre;
    const double q = std::hypot(p.x(), p.y()) - 0.25;
    return std::hypot(q, p.z()) - 0.1;
  };
  const LeafOctree half = adaptive_octree(
      6, [&](const Vec3& x, double w) { return x.x() < 0.5 || w > 0.2; }, torus);
  const HalfedgeMesh t = dual_marching_cubes(half, progress, &report);
  expect_closed_manifold(t, "half-refined torus");
  EXPECT_TRUE(report.build.manifold());
  EXPECT_EQ(euler_characteristic(t), 0);

  // Random values at the leaves of a random octree: ambiguous faces and collapsed cells
  // everywhere, and still no crack.
  uint64_t state = 99;
  auto random = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  const LeafOctree noise = adaptive_octree(
      5, [&](const Vec3&, double) { return random() < 0.6; },
      [&](const Vec3& x) {
        const bool border = x.minCoeff() < 0.1 || x.maxCoeff() > 0.9;
        return border ? 1.0 : random() - 0.5;
      });
  const HalfedgeMesh n = dual_marching_cubes(noise, progress, &report);
  // A cell collapsed where leaves of different sizes meet can, with such values, join two
  // sheets at a vertex or an edge; the builder splits them apart, so the mesh stays a valid
  // manifold (smooth fields, as above, need no such repair). They stay rare.
  EXPECT_GT(n.n_faces(), 500u);
  EXPECT_MESH_VALID(n);
  const size_t repairs = report.build.non_manifold_edges + report.build.non_manifold_vertices;
  EXPECT_LT(repairs, n.n_faces() / 200);
  EXPECT_LE(boundary_loops(n).size(), repairs);
}
