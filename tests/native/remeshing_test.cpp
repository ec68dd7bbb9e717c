// Edge-flip optimization and isotropic remeshing, with measured figures: Delaunay in the plane,
// energies lowered, shape kept within the bound, target edge lengths, valence 6, good angles,
// features and boundaries in place.
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/random.h"
#include "core/measures/distance.h"
#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/mesh/topology.h"
#include "core/remeshing/edge_flips.h"
#include "core/remeshing/isotropic_remeshing.h"
#include "core/samples/samples.h"
#include "core/spatial/triangle_bvh.h"
#include "test_util.h"

using namespace polylab;

namespace {

// The two angles opposite an interior edge, summed (radians).
double opposite_angle_sum(const HalfedgeMesh& m, EdgeId e) {
  double sum = 0;
  for (int side = 0; side < 2; ++side) {
    const HalfedgeId h = m.halfedge(e, side);
    const Vec3 &a = m.position(m.from_vertex(h)), &b = m.position(m.to_vertex(h)),
               &c = m.position(m.to_vertex(m.next(h)));
    const Vec3 u = a - c, w = b - c;
    sum += std::atan2(u.cross(w).norm(), u.dot(w));
  }
  return sum;
}

// A planar grid with jittered vertices and every diagonal flipped at random: far from Delaunay.
HalfedgeMesh scrambled_grid() {
  HalfedgeMesh m = make_grid(24, 24);
  Random rng(3);
  for (Vec3& p : m.positions())
    if (p.x() > 0 && p.x() < 1 && p.y() > 0 && p.y() < 1)
      p += Vec3(0.3 * rng.uniform(-1, 1), 0.3 * rng.uniform(-1, 1), 0) / 24;
  for (EdgeId e : m.edges())
    if (is_flip_ok(m, e) && rng.uniform(0, 1) < 0.5) {
      const HalfedgeId h = m.halfedge(e, 0);
      const Vec3 &a = m.position(m.from_vertex(h)), &b = m.position(m.to_vertex(h)),
                 &c = m.position(m.to_vertex(m.next(h))),
                 &d = m.position(m.to_vertex(m.next(m.halfedge(e, 1))));
      if ((d - a).cross(c - a).z() > 0 && (b - d).cross(c - d).z() > 0)
        flip(m, e);  // stays embedded
    }
  return m;
}

// Flips about `fraction` of the edges at random, where the two triangles stay unfolded.
void scramble(HalfedgeMesh& m, double fraction, uint64_t seed, bool flat_only = false) {
  Random rng(seed);
  for (EdgeId e : m.edges()) {
    if (!is_flip_ok(m, e) || rng.uniform(0, 1) >= fraction) continue;
    if (flat_only && face_normal(m, m.face(e, 0)).dot(face_normal(m, m.face(e, 1))) < 1 - 1e-12)
      continue;
    const HalfedgeId h = m.halfedge(e, 0);
    const Vec3 &a = m.position(m.from_vertex(h)), &b = m.position(m.to_vertex(h)),
               &c = m.position(m.to_vertex(m.next(h))),
               &d = m.position(m.to_vertex(m.next(m.halfedge(e, 1))));
    const Vec3 n = (b - a).cross(c - a) + (a - b).cross(d - b);
    if ((d - a).cross(c - a).dot(n) > 0 && (b - d).cross(c - d).dot(n) > 0) flip(m, e);
  }
}

// A sphere whose edges were flipped at random: the same points, bad valences and angles.
HalfedgeMesh scrambled_sphere() {
  HalfedgeMesh m = make_icosphere(1.0, 4);
  scramble(m, 0.3, 5);
  return m;
}

double interior_valence6_fraction(const HalfedgeMesh& m) {
  return mesh_quality(m).interior_valence6;
}

}  // namespace

TEST(Flips, MinAngleGivesDelaunayInThePlane) {
  HalfedgeMesh m = scrambled_grid();
  const std::vector<Vec3> positions = m.positions();
  size_t non_delaunay = 0;
  for (EdgeId e : m.edges())
    non_delaunay += !m.is_boundary(e) && opposite_angle_sum(m, e) > M_PI + 1e-9;
  ASSERT_GT(non_delaunay, 100u);
  FlipParams p;
  p.energy = FlipEnergy::MinAngle;
  const FlipReport r = optimize_flips(m, p, quiet);
  EXPECT_GT(r.flips, 100u);
  EXPECT_GT(r.energy_after, r.energy_before);
  EXPECT_MESH_VALID(m);
  EXPECT_EQ(m.positions(), positions);
  for (EdgeId e : m.edges()) {
    if (!m.is_boundary(e)) {
      EXPECT_LE(opposite_angle_sum(m, e), M_PI + 1e-7);
    }
  }
  EXPECT_NEAR(surface_area(m), 1.0, 1e-12);  // still a flat, unfolded unit square
}

TEST(Flips, ValenceAndDihedralLowerTheirEnergyWithinTheBound) {
  const HalfedgeMesh input = scrambled_sphere();
  for (FlipEnergy energy : {FlipEnergy::Valence, FlipEnergy::Dihedral, FlipEnergy::MinAngle}) {
    HalfedgeMesh m = input;
    FlipParams p;
    p.energy = energy;
    p.max_deviation = 0.01;
    const FlipReport r = optimize_flips(m, p, quiet);
    EXPECT_GT(r.flips, 100u);
    EXPECT_MESH_VALID(m);
    EXPECT_EQ(genus(m), 0);
    if (energy == FlipEnergy::MinAngle) {
      EXPECT_GT(r.energy_after, r.energy_before);
    } else {
      EXPECT_LT(r.energy_after, 0.5 * r.energy_before);
    }
    const DistanceReport d = mesh_distance(m, input, {50000, 1}, quiet);
    EXPECT_LT(d.hausdorff, 0.01);
  }
  // Valence flips bring back regular vertices (greedy flips stop in a local minimum: the
  // icosphere's 97% are not reached).
  HalfedgeMesh m = input;
  FlipParams p;
  p.energy = FlipEnergy::Valence;
  optimize_flips(m, p, quiet);
  EXPECT_GT(interior_valence6_fraction(m), interior_valence6_fraction(input) + 0.2);
  std::printf("[ figures  ] valence 6: scrambled %.1f%%, after valence flips %.1f%%\n",
              100 * interior_valence6_fraction(input), 100 * interior_valence6_fraction(m));
}

TEST(Flips, TheBoundKeepsSharpEdges) {
  HalfedgeMesh cube = make_cube(2.0, 6);
  scramble(cube, 0.5, 9, true);
  ASSERT_NEAR(surface_area(cube), 24.0, 1e-12);
  for (FlipEnergy energy : {FlipEnergy::MinAngle, FlipEnergy::Valence}) {
    HalfedgeMesh m = cube;
    FlipParams p;
    p.energy = energy;
    p.max_deviation = 1e-6;
    EXPECT_GT(optimize_flips(m, p, quiet).flips, 10u);
    EXPECT_NEAR(enclosed_volume(m), 8.0, 1e-9);
    EXPECT_NEAR(surface_area(m), 24.0, 1e-9);
  }
  // On a sphere no quad is planar: a tiny bound refuses every flip.
  HalfedgeMesh sphere = scrambled_sphere();
  FlipParams p;
  p.max_deviation = 1e-9;
  EXPECT_EQ(optimize_flips(sphere, p, quiet).flips, 0u);
}

TEST(Flips, RefusesPolygons) {
  HalfedgeMesh quads = make_grid(3, 3, 1, 1, true);
  EXPECT_THROW(optimize_flips(quads, {}, quiet), InputError);
}

TEST(Remesh, ClosedSurfacesReachTargetValenceAndAngles) {
  // The aim of 90% valence 6: greedy flips alone stop at 91% on the torus, 82% on the
  // sphere and 81% on the bunny (5-7 dislocations no greedy flip moves); with the rounds of
  // random neutral flips that let them meet, 95.9%, 91.6% and 91.2%.
  struct Case {
    const char* name;
    HalfedgeMesh mesh;
    double edge;
    double valence6;
  };
  Case cases[] = {{"torus", make_torus(1.0, 0.4, 96, 24), 0.03, 0.9},
                  {"bunny", make_bunny(), 0.0, 0.9},
                  {"sphere", scrambled_sphere(), 0.05, 0.9}};
  for (Case& c : cases) {
    SCOPED_TRACE(c.name);
    const HalfedgeMesh input = c.mesh;
    if (c.edge == 0) c.edge = 0.01 * bounding_box(input).diagonal();
    HalfedgeMesh m = input;
    IsotropicRemeshParams p;
    p.target_edge_length = c.edge;
    p.feature_angle = 0;  // smooth surfaces: no feature may excuse a small angle
    const IsotropicRemeshReport r = remesh_isotropic(m, p, quiet);
    EXPECT_GT(r.splits + r.collapses, 100u);
    EXPECT_MESH_VALID(m);
    EXPECT_EQ(genus(m), genus(input));
    EXPECT_EQ(boundary_loops(m).size(), boundary_loops(input).size());
    const double mean = edge_length_stats(m).mean;
    EXPECT_NEAR(mean / c.edge, 1.0, 0.1);
    const QualityReport q = mesh_quality(m);
    EXPECT_GE(q.interior_valence6, c.valence6);
    EXPECT_GE(q.min_angle, 20.0);
    const DistanceReport d = mesh_distance(m, input, {100000, 1}, quiet);
    EXPECT_LT(d.hausdorff, c.edge);  // no detail finer than an edge is lost
    std::printf(
        "[ figures  ] %s: %zu faces, mean edge %.4f (target %.4f), valence 6 %.1f%%, min angle "
        "%.1f, "
        "Hausdorff %.2e of the diagonal\n",
        c.name, m.n_faces(), mean, c.edge, 100 * q.interior_valence6, q.min_angle,
        d.hausdorff / d.diagonal);
  }
}

// After few iterations, valence flips and collapses leave thin triangles that relaxation has
// not opened up yet; the last pass of min-angle flips removes them. On this bumpy sphere the
// smallest angle was 24.2 degrees (3 iterations) and 23.5 (5) without it; with it, 30.6 and
// 28.7.
TEST(Remesh, FewIterationsLeaveNoThinTriangles) {
  HalfedgeMesh input = make_icosphere(1.0, 5);
  for (Vec3& p : input.positions())
    p *= 1 + 0.08 * std::sin(6 * p.x()) * std::sin(5 * p.y()) * std::sin(4 * p.z());
  for (int iterations : {3, 5}) {
    HalfedgeMesh m = input;
    IsotropicRemeshParams p;
    p.target_edge_length = 1.2 * edge_length_stats(input).mean;
    p.iterations = iterations;
    remesh_isotropic(m, p, quiet);
    EXPECT_MESH_VALID(m);
    const QualityReport q = mesh_quality(m);
    EXPECT_GT(q.min_angle, 25.0) << iterations;
    EXPECT_GT(q.interior_valence6, 0.75) << iterations;
  }
}

TEST(Remesh, KeepsFeaturesAndBoundaries) {
  // A cube: corners fixed, edges along the cube's edges, the volume exact.
  HalfedgeMesh cube = make_cube(2.0, 8);
  IsotropicRemeshParams p;
  p.target_edge_length = 0.1;
  const IsotropicRemeshReport r = remesh_isotropic(cube, p, quiet);
  EXPECT_EQ(r.corners, 8u);
  EXPECT_MESH_VALID(cube);
  EXPECT_NEAR(enclosed_volume(cube), 8.0, 1e-9);
  EXPECT_NEAR(surface_area(cube), 24.0, 1e-9);
  size_t corners = 0;
  for (VertexId v : cube.vertices())
    corners += (cube.position(v).cwiseAbs() - Vec3::Ones()).norm() < 1e-12;
  EXPECT_EQ(corners, 8u);
  const QualityReport q = mesh_quality(cube);
  EXPECT_GE(q.min_angle, 20.0);
  EXPECT_GE(q.interior_valence6, 0.8);

  // An open bumpy square: the boundary stays on the square's sides, its corners stay.
  HalfedgeMesh sheet = make_grid(30, 10, 3.0, 1.0);
  for (Vec3& v : sheet.positions()) v.z() = 0.1 * std::sin(2 * v.x()) * std::sin(3 * v.y());
  const HalfedgeMesh input = sheet;
  p.target_edge_length = 0.05;
  remesh_isotropic(sheet, p, quiet);
  EXPECT_MESH_VALID(sheet);
  const auto loops = boundary_loops(sheet);
  ASSERT_EQ(loops.size(), 1u);
  for (HalfedgeId h : loops[0]) {
    const Vec3& x = sheet.position(sheet.to_vertex(h));
    const double off =
        std::min({std::abs(x.x()), std::abs(x.x() - 3), std::abs(x.y()), std::abs(x.y() - 1)});
    EXPECT_LT(off, 1e-12);
    EXPECT_LT(std::abs(x.z() - 0.1 * std::sin(2 * x.x()) * std::sin(3 * x.y())), 2e-3);
  }
  for (const Vec2& xy : {Vec2(0, 0), Vec2(3, 0), Vec2(0, 1), Vec2(3, 1)}) {
    const Vec3 corner(xy.x(), xy.y(), 0.1 * std::sin(2 * xy.x()) * std::sin(3 * xy.y()));
    double nearest = INFINITY;
    for (VertexId v : sheet.vertices())
      nearest = std::min(nearest, (sheet.position(v) - corner).norm());
    EXPECT_LT(nearest, 1e-12) << corner.transpose();
  }
  EXPECT_NEAR(edge_length_stats(sheet).mean / 0.05, 1.0, 0.1);
}

TEST(Remesh, EveryVertexLandsOnARoughOpenScan) {
  // Projection onto a noisy scan with holes: after the last relaxation every free vertex is
  // on the input (the walks and the BVH find points of it), the rims stay on the rims.
  const HalfedgeMesh input = rough_open_bunny();
  HalfedgeMesh m = input;
  IsotropicRemeshParams p;
  p.target_edge_length = 0.006 * bounding_box(input).diagonal();  // finer than the input
  p.iterations = 5;
  remesh_isotropic(m, p, quiet);
  EXPECT_MESH_VALID(m);
  EXPECT_EQ(boundary_loops(m).size(), boundary_loops(input).size());
  EXPECT_GT(m.n_faces(), 2 * input.n_faces());
  const TriangleBvh surface(input);
  double farthest = 0;
  for (VertexId v : m.vertices())
    farthest = std::max(farthest, surface.closest(m.position(v)).distance);
  EXPECT_LT(farthest, 1e-12 * bounding_box(input).diagonal());
  const DistanceReport d = mesh_distance(m, input, {100000, 1}, quiet);
  EXPECT_LT(d.hausdorff, p.target_edge_length);  // no detail finer than an edge is lost
  std::printf("[ figures  ] %zu faces, Hausdorff %.3f edges, RMS %.4f edges\n", m.n_faces(),
              d.hausdorff / p.target_edge_length, d.rms / p.target_edge_length);
}

TEST(Remesh, RefusesBadInputAndKeepsTheMesh) {
  HalfedgeMesh m = make_icosphere(1.0, 2);
  const size_t faces = m.n_faces();
  IsotropicRemeshParams p;
  p.target_edge_length = 0;
  EXPECT_THROW(remesh_isotropic(m, p, quiet), InputError);
  p.target_edge_length = 1e-6;  // about 10^13 triangles
  EXPECT_THROW(remesh_isotropic(m, p, quiet), InputError);
  EXPECT_EQ(m.n_faces(), faces);
  HalfedgeMesh quads = make_grid(3, 3, 1, 1, true);
  p.target_edge_length = 0.1;
  EXPECT_THROW(remesh_isotropic(quads, p, quiet), InputError);
}
