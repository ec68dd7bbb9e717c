// Quadric simplification with measured figures: error against the input, topology kept,
// boundaries in place, planar regions down to two triangles, attributes carried along.
#include <gtest/gtest.h>

#include <cmath>

#include "core/measures/distance.h"
#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/samples/samples.h"
#include "core/simplification/qem_simplification.h"
#include "test_util.h"

using namespace polylab;

namespace {

// Off runs the batched loop on compact arrays; Auto tracks the distance on these small inputs
// and runs the halfedge loop.
QemReport simplify(HalfedgeMesh& m, size_t target_faces, double max_error = INFINITY,
                   DistanceTracking tracking = DistanceTracking::Auto) {
  QemParams p;
  p.target_faces = target_faces;
  p.max_error = max_error;
  p.track_distance = tracking;
  const QemReport r = simplify_qem(m, p, quiet);
  m.garbage_collection();
  return r;
}

// The largest distance from any point of polyline loops `from` (sampled) to polyline loops `to`.
double boundary_distance(const HalfedgeMesh& from, const HalfedgeMesh& to) {
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (const auto& loop : boundary_loops(to))
    for (HalfedgeId h : loop)
      segments.push_back({to.position(to.from_vertex(h)), to.position(to.to_vertex(h))});
  double worst = 0;
  for (const auto& loop : boundary_loops(from))
    for (HalfedgeId h : loop)
      for (double t = 0; t <= 1; t += 0.1) {
        const Vec3 x =
            (1 - t) * from.position(from.from_vertex(h)) + t * from.position(from.to_vertex(h));
        double best = INFINITY;
        for (const auto& [a, b] : segments) {
          const Vec3 d = b - a;
          const double s = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
          best = std::min(best, (a + s * d - x).norm());
        }
        worst = std::max(worst, best);
      }
  return worst;
}

}  // namespace

// The npm bunny has 3,674 triangles, so 10% leaves 367. The default tracks the distance to
// the input at this size: we measure 0.81% of the diagonal (the quadric alone: 1.37%;
// meshoptimizer's simplifier: 1.97%).
TEST(Qem, BunnyToTenPercentStaysClose) {
  const HalfedgeMesh bunny = make_bunny();
  HalfedgeMesh m = bunny;
  const size_t target = bunny.n_faces() / 10;
  const QemReport r = simplify(m, target);
  EXPECT_TRUE(r.tracked);
  // Interior collapses remove two faces: an odd target is missed by one.
  EXPECT_LE(target - m.n_faces(), 1u);
  EXPECT_EQ(r.faces_after, m.n_faces());
  EXPECT_MESH_VALID(m);
  EXPECT_EQ(boundary_loops(m).size(), boundary_loops(bunny).size());
  EXPECT_EQ(genus(m), genus(bunny));
  const DistanceReport d = mesh_distance(m, bunny, {200000, 1}, quiet);
  EXPECT_LT(d.hausdorff / d.diagonal, 0.01);
  EXPECT_LT(d.rms / d.diagonal, 0.0025);
}

// Tracking the distance lowers the largest error at every coarse target, and the distance it
// reports is close to the one measured afterwards (it samples the faces; Metro-style sampling
// with 100,000 points finds at most a fifth more). Without tracking, the reported bound is the
// quadric's, a sum over planes, several times the real distance.
TEST(Qem, DistanceTrackingLowersTheErrorAndReportsIt) {
  Progress quiet_progress;
  for (const HalfedgeMesh& input : {make_bunny(), make_torus(1.0, 0.4, 96, 48)}) {
    for (double ratio : {0.05, 0.1, 0.2}) {
      DistanceReport d[2];
      QemReport r[2];
      for (int tracked = 0; tracked < 2; ++tracked) {
        HalfedgeMesh m = input;
        QemParams p;
        p.target_faces = size_t(ratio * double(input.n_faces()));
        p.track_distance = tracked ? DistanceTracking::On : DistanceTracking::Off;
        r[tracked] = simplify_qem(m, p, quiet_progress);
        m.garbage_collection();
        EXPECT_MESH_VALID(m);
        EXPECT_EQ(r[tracked].tracked, bool(tracked));
        d[tracked] = mesh_distance(m, input, {100000, 1}, quiet_progress);
      }
      EXPECT_LT(d[1].hausdorff, d[0].hausdorff) << ratio;
      EXPECT_LT(d[1].rms, 1.05 * d[0].rms) << ratio;  // it minimizes the largest distance
      EXPECT_LT(d[1].hausdorff, 1.2 * r[1].max_error) << ratio;
      EXPECT_GT(r[0].max_error, 2 * d[0].hausdorff) << ratio;
    }
  }
}

// With tracking, the error bound applies to the distance itself, not to the quadric's far
// larger sum: the result is much coarser than the quadric's bound allows, and its measured
// distance stays within a fifth of the bound (the tracker samples the surfaces).
TEST(Qem, TrackedErrorBoundHolds) {
  const HalfedgeMesh bunny = make_bunny();
  HalfedgeMesh m = bunny;
  const double diagonal = bounding_box(bunny).diagonal();
  const QemReport r = simplify(m, 0, 0.005 * diagonal);
  EXPECT_TRUE(r.tracked);
  EXPECT_TRUE(r.stopped_by_error);
  EXPECT_LE(r.max_error, 0.005 * diagonal);
  HalfedgeMesh by_quadric = bunny;
  QemParams p;
  p.max_error = 0.005 * diagonal;
  p.track_distance = DistanceTracking::Off;
  simplify_qem(by_quadric, p, quiet);
  by_quadric.garbage_collection();
  EXPECT_LT(3 * m.n_faces(), by_quadric.n_faces());  // we measure 502 against 1854
  const DistanceReport d = mesh_distance(m, bunny, {200000, 1}, quiet);
  EXPECT_LT(d.hausdorff, 1.2 * 0.005 * diagonal);
}

constexpr DistanceTracking kBothLoops[] = {DistanceTracking::Auto, DistanceTracking::Off};

TEST(Qem, ClosedMeshesKeepTopologyAtOnePercent) {
  for (const DistanceTracking tracking : kBothLoops)
    for (const HalfedgeMesh& input : {make_icosphere(1.0, 5), make_torus(1.0, 0.4, 96, 48)}) {
      HalfedgeMesh m = input;
      const size_t target = input.n_faces() / 100;
      simplify(m, target, INFINITY, tracking);
      EXPECT_LE(m.n_faces(), target + 1);
      EXPECT_MESH_VALID(m);
      EXPECT_TRUE(boundary_loops(m).empty());
      EXPECT_EQ(genus(m), genus(input));
      EXPECT_EQ(connected_components(m).count, 1u);
      EXPECT_EQ(mesh_quality(m).degenerate_faces, 0u);
    }
}

// An open height field: with an error bound, the boundary may lose vertices but every point of
// the old boundary stays within the bound of the new one, and the new one lies on the old.
TEST(Qem, BoundaryPreservedWithinErrorBound) {
  HalfedgeMesh input = make_grid(40, 40);
  for (Vec3& p : input.positions()) p.z() = 0.1 * std::sin(3 * p.x()) * std::cos(2 * p.y());
  for (const DistanceTracking tracking : kBothLoops) {
    HalfedgeMesh m = input;
    const double bound = 0.002;
    const QemReport r = simplify(m, 0, bound, tracking);
    EXPECT_TRUE(r.stopped_by_error);
    EXPECT_LT(m.n_faces(), input.n_faces() / 5);
    EXPECT_MESH_VALID(m);
    ASSERT_EQ(boundary_loops(m).size(), 1u);
    EXPECT_LT(boundary_distance(input, m), bound);
    EXPECT_LT(boundary_distance(m, input), bound);
    const DistanceReport d = mesh_distance(m, input, {100000, 1}, quiet);
    EXPECT_LT(d.hausdorff, 2 * bound);
  }
}

TEST(Qem, PlanarRegionsBecomeTwoTrianglesEach) {
  for (const DistanceTracking tracking : kBothLoops) {
    HalfedgeMesh grid = make_grid(20, 20, 2.0, 1.0);
    simplify(grid, 0, 1e-6, tracking);
    EXPECT_EQ(grid.n_faces(), 2u);
    EXPECT_EQ(grid.n_vertices(), 4u);
    EXPECT_NEAR(surface_area(grid), 2.0, 1e-12);

    HalfedgeMesh cube = make_cube(2.0, 16);
    simplify(cube, 0, 1e-6, tracking);
    EXPECT_EQ(cube.n_faces(), 12u);
    EXPECT_EQ(cube.n_vertices(), 8u);
    EXPECT_NEAR(enclosed_volume(cube), 8.0, 1e-9);
    EXPECT_MESH_VALID(cube);
  }
}

// Normals and colours follow the surface; corner UVs across a seam stay on their side of it.
TEST(Qem, AttributesAreCarriedAlong) {
  for (const DistanceTracking tracking : kBothLoops) {
    HalfedgeMesh m = make_icosphere(1.0, 5);
    auto normal = m.vertex_property<Vec3>("v:normal");
    auto color = m.vertex_property<Eigen::Vector3f>("v:color");
    for (VertexId v : m.vertices()) {
      normal[v] = m.position(v).normalized();
      color[v] = (0.5 * (m.position(v) + Vec3::Ones())).cast<float>();
    }
    auto field = m.vertex_property<double>("v:height");
    for (VertexId v : m.vertices()) field[v] = m.position(v).z();
    simplify(m, m.n_faces() / 20, INFINITY, tracking);
    normal = m.get_vertex_property<Vec3>("v:normal");
    color = m.get_vertex_property<Eigen::Vector3f>("v:color");
    double worst_normal = 0, worst_color = 0;
    for (VertexId v : m.vertices()) {
      const Vec3 p = m.position(v).normalized();
      worst_normal =
          std::max(worst_normal, std::acos(std::min(1.0, normal[v].dot(p))) * 180 / M_PI);
      worst_color =
          std::max(worst_color, (color[v].cast<double>() - 0.5 * (p + Vec3::Ones())).norm());
    }
    EXPECT_LT(worst_normal, 3.0);
    EXPECT_LT(worst_color, 0.03);
    // A scalar field stays with the vertices it was on (not blended): near their new places.
    field = m.get_vertex_property<double>("v:height");
    ASSERT_TRUE(field);
    double worst_field = 0;
    for (VertexId v : m.vertices())
      worst_field = std::max(worst_field, std::abs(field[v] - m.position(v).normalized().z()));
    EXPECT_LT(worst_field, 0.2);
  }

  // A cylinder unrolled: u = angle / 2 pi, cut along angle 0 (u is 0 on one side, 1 on the other).
  HalfedgeMesh tube = make_cylinder(1.0, 2.0, 64, 32);
  auto angle_u = [](const Vec3& p) {
    return std::atan2(p.y(), p.x()) / (2 * M_PI) + (p.y() < 0 ? 1.0 : 0.0);
  };
  auto expected_uv = [&](const HalfedgeMesh& t, HalfedgeId h) {
    const Vec3 p = t.position(t.to_vertex(h));
    double u = angle_u(p);
    if (angle_u(face_centroid(t, t.face(h))) > 0.5 && u < 0.25) u += 1;  // the far side of the seam
    return Vec2(u, p.z() / 2);
  };
  auto uv = tube.halfedge_property<Vec2>("h:texcoord");
  for (FaceId f : tube.faces())
    for (HalfedgeId h : tube.halfedges(f)) uv[h] = expected_uv(tube, h);
  simplify(tube, tube.n_faces() / 5);
  uv = tube.get_halfedge_property<Vec2>("h:texcoord");
  double worst_uv = 0;
  for (FaceId f : tube.faces())
    for (HalfedgeId h : tube.halfedges(f))
      worst_uv = std::max(worst_uv, (uv[h] - expected_uv(tube, h)).norm());
  EXPECT_LT(worst_uv, 0.02);
}

TEST(Qem, AspectRatioCapKeepsSliversOut) {
  HalfedgeMesh input = make_icosphere(1.0, 5);
  for (Vec3& p : input.positions()) p *= 1 + 0.2 * std::sin(5 * p.x()) * std::sin(4 * p.y());
  {  // Without the cap (the batched loop, the faster), the cap has work to do.
    HalfedgeMesh free = input;
    simplify(free, input.n_faces() / 20, INFINITY, DistanceTracking::Off);
    EXPECT_GT(mesh_quality(free).max_aspect_ratio, 8.0);
  }
  for (const DistanceTracking tracking : kBothLoops) {
    HalfedgeMesh capped = input;
    QemParams p;
    p.target_faces = input.n_faces() / 20;
    p.track_distance = tracking;
    p.max_aspect_ratio = 8;
    simplify_qem(capped, p, quiet);
    capped.garbage_collection();
    EXPECT_LE(mesh_quality(capped).max_aspect_ratio, 8.0);
  }
}

// A simulated range scan as the batched loop meets it: open (holes cut), noisy, unevenly
// dense. Down to 10% and 2%, it keeps its boundaries, genus and parts, makes no degenerate
// face, and stays about as close as the halfedge loop does, its holes' rims too.
TEST(Qem, BatchedLoopKeepsTopologyOnAnOpenNoisyScan) {
  HalfedgeMesh scan = make_sample("noisy-bunny");
  std::vector<FaceId> cut;
  const size_t n = scan.n_vertices();
  for (const size_t seed : {size_t(0), n / 3, 2 * n / 3})
    for (FaceId f : scan.faces())
      for (VertexId v : scan.vertices(f))
        if ((scan.position(v) - scan.position(VertexId(uint32_t(seed)))).norm() < 0.5) {
          cut.push_back(f);
          break;
        }
  for (FaceId f : cut)
    if (!scan.is_deleted(f)) scan.delete_face(f);
  scan.garbage_collection();
  const size_t loops = boundary_loops(scan).size();
  ASSERT_GE(loops, 2u);
  for (const double ratio : {0.1, 0.02}) {
    SCOPED_TRACE(ratio);
    HalfedgeMesh m = scan;
    const size_t target = size_t(ratio * double(scan.n_faces()));
    const QemReport r = simplify(m, target, INFINITY, DistanceTracking::Off);
    EXPECT_FALSE(r.tracked);
    EXPECT_LE(m.n_faces(), target + 1);
    EXPECT_EQ(r.faces_after, m.n_faces());
    EXPECT_MESH_VALID(m);
    EXPECT_EQ(boundary_loops(m).size(), loops);
    EXPECT_EQ(genus(m), genus(scan));
    EXPECT_EQ(connected_components(m).count, connected_components(scan).count);
    EXPECT_EQ(mesh_quality(m).degenerate_faces, 0u);
    const DistanceReport d = mesh_distance(m, scan, {100000, 1}, quiet);
    // Measured (fractions of the diagonal) at 10% and 2%: Hausdorff 3.8% and 7.0%, RMS 0.55%
    // and 1.7%, the rims 2.5% and 3.9%; the halfedge loop untracked gave 3.1% and 8.0%, 0.52%
    // and 1.5%, 2.6% and 4.5%.
    const bool fine = ratio > 0.05;
    EXPECT_LT(d.hausdorff / d.diagonal, fine ? 0.045 : 0.09);
    EXPECT_LT(d.rms / d.diagonal, fine ? 0.007 : 0.02);
    EXPECT_LT(boundary_distance(scan, m) / d.diagonal, fine ? 0.03 : 0.045);
  }
}

// Without the boundary's constraint planes, edges inside that join two rim vertices become
// cheap; collapsing one would pinch the surface at a vertex. The topology still holds.
TEST(Qem, FreeBoundariesStillKeepTheTopology) {
  // A wavy grid, and a strip one quad wide, all of whose vertices are on the rim.
  HalfedgeMesh grid = make_grid(30, 30), strip = make_grid(40, 1, 4.0, 0.1);
  for (HalfedgeMesh* input : {&grid, &strip})
    for (Vec3& p : input->positions()) p.z() = 0.05 * std::sin(7 * p.x()) * std::cos(5 * p.y());
  for (const DistanceTracking tracking : kBothLoops)
    for (const HalfedgeMesh* input : {&grid, &strip}) {
      HalfedgeMesh m = *input;
      QemParams p;
      p.target_faces = 20;
      p.preserve_boundary = false;
      p.track_distance = tracking;
      simplify_qem(m, p, quiet);
      m.garbage_collection();
      // The strip's rim edges can go (some, before faces turn too far); the grid gets there.
      EXPECT_LE(m.n_faces(), input == &grid ? 21u : input->n_faces() - 4);
      EXPECT_MESH_VALID(m);
      EXPECT_EQ(boundary_loops(m).size(), 1u);
      EXPECT_EQ(genus(m), 0);
      EXPECT_EQ(mesh_quality(m).degenerate_faces, 0u);
    }
}

// A cancel in the middle of the batched loop leaves a valid mesh with the collapses made so
// far: fewer faces than the input, more than the target.
TEST(Qem, ACancelledBatchedRunLeavesAValidMesh) {
  HalfedgeMesh m = make_icosphere(1.0, 6);  // 81,920 faces: past tracking
  const size_t faces = m.n_faces();
  int steps = 0;
  Progress cancel_soon([&](double, const std::string&) { ++steps; }, [&] { return steps >= 3; },
                       std::chrono::milliseconds(0));
  QemParams p;
  p.target_faces = faces / 100;
  EXPECT_THROW(simplify_qem(m, p, cancel_soon), Cancelled);
  m.garbage_collection();
  EXPECT_MESH_VALID(m);
  EXPECT_LT(m.n_faces(), faces);
  EXPECT_GT(m.n_faces(), p.target_faces);
  EXPECT_EQ(genus(m), 0);
}

TEST(Qem, BadInputIsRefusedAndLeavesTheMesh) {
  HalfedgeMesh quads = make_grid(4, 4, 1.0, 1.0, true);
  const size_t faces = quads.n_faces();
  try {
    simplify(quads, 4);
    FAIL() << "quads accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangulate"), std::string::npos) << e.what();
  }
  EXPECT_EQ(quads.n_faces(), faces);
  HalfedgeMesh tri = make_grid(4, 4);
  QemParams p;
  p.max_error = -1;
  EXPECT_THROW(simplify_qem(tri, p, quiet), InputError);
}

TEST(Distance, IdenticalAndOffsetSurfaces) {
  const HalfedgeMesh sphere = make_icosphere(1.0, 4);
  const DistanceReport same = mesh_distance(sphere, sphere, {20000, 1}, quiet);
  EXPECT_LT(same.hausdorff, 1e-12);
  EXPECT_LT(same.rms, 1e-12);
  // A copy scaled by 1.01: every face plane moves out by 1% of its distance to the centre
  // (0.9990 to 1 for this sphere), so distances lie in [0.00999, 0.01].
  HalfedgeMesh bigger = sphere;
  for (Vec3& p : bigger.positions()) p *= 1.01;
  const DistanceReport d = mesh_distance(bigger, sphere, {20000, 1}, quiet);
  EXPECT_NEAR(d.hausdorff, 0.01, 2e-5);
  EXPECT_NEAR(d.rms, 0.01, 2e-5);
  EXPECT_NEAR(d.forward.max, d.backward.max, 2e-5);
  for (VertexId v : bigger.vertices()) EXPECT_NEAR(d.vertex_distance[v.idx()], 0.01, 2e-5);
  EXPECT_THROW(mesh_distance(sample_surface(sphere, {100, false, 1}), sphere, {}, quiet),
               InputError);
}

TEST(Quality, RightTrianglesAndIcosphereValences) {
  const QualityReport grid = mesh_quality(make_grid(10, 10));
  EXPECT_NEAR(grid.min_angle, 45.0, 1e-9);
  EXPECT_NEAR(grid.max_aspect_ratio, (std::sqrt(2.0) / 2) / (2 - std::sqrt(2.0)), 1e-9);
  EXPECT_EQ(grid.min_angle_histogram[7], 200u);  // the 42-48 degree bin
  const HalfedgeMesh ico = make_icosphere(1.0, 3);
  const QualityReport q = mesh_quality(ico);
  EXPECT_EQ(q.valence_histogram[5], 12u);
  EXPECT_EQ(q.valence_histogram[6], ico.n_vertices() - 12);
  EXPECT_NEAR(q.interior_valence6, double(ico.n_vertices() - 12) / double(ico.n_vertices()), 1e-12);
}
