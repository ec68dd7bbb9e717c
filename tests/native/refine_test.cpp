// Delaunay refinement: every triangle reaches the smallest angle and the largest area asked
// for, except at input angles smaller than the method can mend (where no angle gets smaller
// than Shewchuk's bound for concentric shells); the result is still constrained Delaunay,
// covers the same area and keeps every segment; new points on a terrain keep to its surface.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/delaunay/refine_2d.h"
#include "core/geometry/predicates.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

struct Segment {
  Vec2 a, b;
};

double degrees_smallest_angle(const Vec2& a, const Vec2& b, const Vec2& c) {
  auto angle = [](const Vec2& at, const Vec2& u, const Vec2& w) {
    const Vec2 du = u - at, dw = w - at;
    return std::atan2(std::abs(du.x() * dw.y() - du.y() * dw.x()), du.dot(dw)) * 180 / M_PI;
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Whether p lies on the segment, up to rounding (split points are rounded off their line).
bool on(const Segment& s, const Vec2& p) {
  const Vec2 d = s.b - s.a;
  const double t = (p - s.a).dot(d) / d.squaredNorm();
  return t > -1e-12 && t < 1 + 1e-12 && (s.a + t * d - p).norm() < 1e-12 * d.norm();
}

struct Summary {
  double area = 0, smallest = 180, largest = 0;
};

// All the points, the input then the new ones, and checks of the refined triangulation:
// counter-clockwise triangles, boundary edges on segments, and every edge that is not on a
// segment locally Delaunay by the exact test (so the whole is constrained Delaunay).
Summary check(const std::vector<Vec2>& input, const Refined2d& r,
              const std::vector<Segment>& segments) {
  std::vector<Vec2> p = input;
  for (const SteinerPoint& s : r.new_points) p.push_back(s.position);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> across;
  Summary out;
  for (const auto& t : r.triangulation.triangles) {
    EXPECT_EQ(orient2d(p[t[0]], p[t[1]], p[t[2]]), 1);
    for (int k = 0; k < 3; ++k) across[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
    const Vec2 u = p[t[1]] - p[t[0]], w = p[t[2]] - p[t[0]];
    const double area = (u.x() * w.y() - u.y() * w.x()) / 2;
    out.area += area;
    out.largest = std::max(out.largest, area);
    out.smallest = std::min(out.smallest, degrees_smallest_angle(p[t[0]], p[t[1]], p[t[2]]));
  }
  auto on_segment = [&](uint32_t u, uint32_t w) {
    for (const Segment& s : segments)
      if (on(s, p[u]) && on(s, p[w])) return true;
    return false;
  };
  size_t checked = 0;
  for (const auto& [edge, apex] : across) {
    const auto other = across.find({edge.second, edge.first});
    if (other == across.end()) {
      EXPECT_TRUE(on_segment(edge.first, edge.second)) << p[edge.first].transpose();
      continue;
    }
    if (on_segment(edge.first, edge.second)) continue;
    EXPECT_LE(incircle(p[edge.first], p[edge.second], p[apex], p[other->second]), 0);
    ++checked;
  }
  EXPECT_GT(checked, 0u);
  return out;
}

std::vector<Segment> loop_segments(const std::vector<Vec2>& corners) {
  std::vector<Segment> out;
  for (size_t k = 0; k < corners.size(); ++k)
    out.push_back({corners[k], corners[(k + 1) % corners.size()]});
  return out;
}

}  // namespace

TEST(DelaunayRefinement, RandomPointsInASquareReachTheAngleAndTheArea) {
  Random random(21);
  std::vector<Vec2> points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 300; ++i) points.emplace_back(random.uniform(), random.uniform());
  // Clusters: a dense one and two points a hair apart.
  for (int i = 0; i < 100; ++i)
    points.emplace_back(0.3 + 0.001 * random.uniform(), 0.7 + 0.001 * random.uniform());
  points.push_back({0.5, 0.5});
  points.push_back({0.5 + 1e-9, 0.5});
  const Delaunay2d plain = delaunay_2d(points, {}, quiet);
  Refine2dParams refine;
  refine.min_angle = 30;
  refine.max_area_fraction = 0.002;
  const Refined2d r = delaunay_refine_2d(points, {}, refine, quiet);
  EXPECT_FALSE(r.capped);
  EXPECT_EQ(r.small_input_angle_triangles, 0u);
  EXPECT_GT(r.triangulation.triangles.size(), plain.triangles.size());
  const Summary s = check(points, r, loop_segments({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_GE(s.smallest, 30 - 1e-9);
  EXPECT_LE(s.largest, 0.002 * (1 + 1e-12));
  EXPECT_NEAR(s.area, 1.0, 1e-12);
  // Every new point lies in the triangle it is placed in, by its weights.
  for (const SteinerPoint& n : r.new_points) {
    Vec2 q = Vec2::Zero();
    for (int k = 0; k < 3; ++k) q += n.weights[k] * points[n.corners[k]];
    EXPECT_LT((q - n.position).norm(), 1e-12);
  }
}

// A regular grid turned by an angle: its borders are straight but for rounding, so the exact
// hull passes over some border points with zero-area slivers beneath (as a scan of a flat
// part projected onto its best-fit plane does), and every circle of four neighbours is
// cocircular or nearly. Splitting such a hull edge once made inverted triangles and a fan
// that did not close.
TEST(DelaunayRefinement, ATurnedGridKeepsItsBordersStraightAndItsArea) {
  for (const double turn : {0.0, 0.3, 1.1, 2.0}) {
    const double c = std::cos(turn), s = std::sin(turn);
    auto turned = [&](double x, double y) { return Vec2(c * x - s * y, s * x + c * y); };
    std::vector<Vec2> points;
    for (int i = 0; i < 400; ++i) points.push_back(turned((i % 20) * 0.05, (i / 20) * 0.05));
    Refine2dParams refine;
    refine.min_angle = 33;
    refine.max_area_fraction = 0.0001;
    const Refined2d r = delaunay_refine_2d(points, {}, refine, quiet);
    EXPECT_FALSE(r.capped);
    const Summary summary =
        check(points, r,
              loop_segments({turned(0, 0), turned(0.95, 0), turned(0.95, 0.95), turned(0, 0.95)}));
    EXPECT_GE(summary.smallest, 33 - 1e-9) << turn;
    EXPECT_NEAR(summary.area, 0.95 * 0.95, 1e-12) << turn;
    EXPECT_LE(summary.largest, 0.0001 * 0.95 * 0.95 * (1 + 1e-9)) << turn;
  }
}

TEST(DelaunayRefinement, APolygonWithAHoleKeepsItsSegmentsAndItsArea) {
  std::vector<Vec2> points;
  Delaunay2dParams params;
  auto loop = [&](const std::vector<Vec2>& corners) {
    const uint32_t first = uint32_t(points.size());
    points.insert(points.end(), corners.begin(), corners.end());
    for (uint32_t k = 0; k < corners.size(); ++k)
      params.constraints.emplace_back(first + k, first + (k + 1) % corners.size());
  };
  // An L-shaped outline, with a rotated square hole and an obtuse notch.
  const std::vector<Vec2> outer = {{0, 0}, {4, 0}, {4, 1}, {2.2, 1.1}, {1, 1}, {1, 3}, {0, 3}};
  const std::vector<Vec2> hole = {{0.3, 1.5}, {0.5, 1.3}, {0.7, 1.5}, {0.5, 1.7}};
  loop(outer);
  loop(hole);
  params.inside_only = true;
  Refine2dParams refine;
  refine.min_angle = 32;
  refine.max_area_fraction = 0.001;
  const Refined2d r = delaunay_refine_2d(points, params, refine, quiet);
  EXPECT_FALSE(r.capped);
  std::vector<Segment> segments = loop_segments(outer), inner = loop_segments(hole);
  segments.insert(segments.end(), inner.begin(), inner.end());
  const Summary s = check(points, r, segments);
  EXPECT_GE(s.smallest, 32 - 1e-9);
  auto shoelace = [](const std::vector<Vec2>& c) {
    double a = 0;
    for (size_t k = 0; k < c.size(); ++k) {
      const Vec2 &u = c[k], &w = c[(k + 1) % c.size()];
      a += (u.x() * w.y() - u.y() * w.x()) / 2;
    }
    return a;
  };
  const double area = shoelace(outer) - shoelace(hole);
  EXPECT_NEAR(s.area, area, 1e-12);
  EXPECT_LE(s.largest, 0.001 * area * (1 + 1e-9));
}

TEST(DelaunayRefinement, EndsAtSmallInputAnglesAndLeavesNoSmallerAngles) {
  // Segments meeting at the corner at 3° and 6° apart, inside a rectangle: Ruppert's method
  // alone would split them forever.
  std::vector<Vec2> points = {{0, 0}, {3, 0}, {3, 2}, {0, 2}};
  Delaunay2dParams params;
  for (uint32_t k = 0; k < 4; ++k) params.constraints.emplace_back(k, (k + 1) % 4);
  for (double degrees : {3.0, 9.0}) {
    const double a = degrees * M_PI / 180;
    points.emplace_back(2.5 * std::cos(a), 2.5 * std::sin(a));
    params.constraints.emplace_back(0, uint32_t(points.size() - 1));
  }
  params.inside_only = true;
  Refine2dParams refine;
  refine.min_angle = 30;
  refine.max_new_points = 100000;
  const Refined2d r = delaunay_refine_2d(points, params, refine, quiet);
  EXPECT_FALSE(r.capped);
  EXPECT_GT(r.small_input_angle_triangles, 0u);
  EXPECT_LT(r.small_input_angle_triangles, 60u);
  std::vector<Segment> segments = loop_segments({{0, 0}, {3, 0}, {3, 2}, {0, 2}});
  segments.push_back({points[0], points[4]});
  segments.push_back({points[0], points[5]});
  const Summary s = check(points, r, segments);
  EXPECT_NEAR(s.area, 6.0, 1e-12);
  // No angle below arctan(sin φ / (2 - cos φ)) for the smallest input angle φ (Shewchuk
  // 2002), and the triangles below 30° all lie in the wedges at the corner.
  const double phi = 3 * M_PI / 180;
  EXPECT_GE(s.smallest, std::atan(std::sin(phi) / (2 - std::cos(phi))) * 180 / M_PI - 1e-9);
  std::vector<Vec2> p = points;
  for (const SteinerPoint& n : r.new_points) p.push_back(n.position);
  for (const auto& t : r.triangulation.triangles)
    if (degrees_smallest_angle(p[t[0]], p[t[1]], p[t[2]]) < 30) {
      const Vec2 c = (p[t[0]] + p[t[1]] + p[t[2]]) / 3;
      EXPECT_LT(std::atan2(c.y(), c.x()) * 180 / M_PI, 9.0) << c.transpose();
    }
}

TEST(DelaunayRefinement, RefusesAnAngleItCannotReach) {
  const std::vector<Vec2> points = {{0, 0}, {1, 0}, {0, 1}};
  Refine2dParams refine;
  refine.min_angle = 61;
  EXPECT_NE(error_of([&] { delaunay_refine_2d(points, {}, refine, quiet); }).find("60"),
            std::string::npos);
}

namespace {}  // namespace

TEST(DelaunayRefinement, TheOperationKeepsATerrainsSurfaceAndAMeshsHoles) {
  // A scanned tilted plane (jittered points, no faces): the new points lie on it too.
  Random random(30);
  PolygonSoup cloud;
  auto height = [](double x, double y) { return 0.2 * x - 0.1 * y + 1; };
  for (int i = 0; i < 500; ++i) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1);
    cloud.positions.emplace_back(x, y, height(x, y));
  }
  Model terrain{build_mesh(cloud).mesh, {}};
  const OpResult r = run_op(terrain, "delaunay.refine", {{"plane", "xy"}, {"min_angle", "30"}});
  EXPECT_MESH_VALID(terrain.mesh);
  EXPECT_GT(terrain.mesh.n_vertices(), 500u);
  EXPECT_EQ(r.figures.at("new_points"), terrain.mesh.n_vertices() - 500);
  EXPECT_GE(r.figures.at("min_angle").get<double>(), 30 - 1e-9);
  for (VertexId v : terrain.mesh.vertices()) {
    const Vec3& p = terrain.mesh.position(v);
    EXPECT_NEAR(p.z(), height(p.x(), p.y()), 1e-12);
  }
  Vec3 up = Vec3::Zero();
  for (FaceId f : terrain.mesh.faces()) up += face_normal(terrain.mesh, f);
  EXPECT_GT(up.z(), 0);
  // An annulus of quads: refined inside its loops, the hole stays, the area too.
  HalfedgeMesh annulus = make_grid(6, 6, 2.0, 2.0, true);
  for (FaceId f : annulus.faces()) {
    const Vec3 c = face_centroid(annulus, f);
    if (std::abs(c.x() - 1) < 0.4 && std::abs(c.y() - 1) < 0.4) annulus.delete_face(f);
  }
  annulus.garbage_collection();
  const double area = surface_area(annulus);
  Model ring{annulus, {}};
  run_op(ring, "delaunay.refine", {{"max_area_ratio", "0.002"}});
  EXPECT_MESH_VALID(ring.mesh);
  EXPECT_EQ(boundary_loops(ring.mesh).size(), 2u);
  EXPECT_NEAR(surface_area(ring.mesh), area, 1e-12);
  EXPECT_GT(ring.mesh.n_faces(), 500u);
  // An angle out of range: a clear message, the model kept.
  const size_t faces = ring.mesh.n_faces();
  EXPECT_NE(error_of([&] {
              run_op(ring, "delaunay.refine", {{"min_angle", "45"}});
            }),
            std::string());
  EXPECT_EQ(ring.mesh.n_faces(), faces);
}
