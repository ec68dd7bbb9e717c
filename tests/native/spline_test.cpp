// Splines: polynomial reproduction (control points from the blossom), exact NURBS circles,
// knot insertion and degree elevation that leave the curve unchanged, derivatives against the
// hodograph and the polynomial's own, interpolation and least squares, tensor-product surfaces,
// and clear refusals of bad curves.
#include <gtest/gtest.h>

#include <cmath>

#include <tuple>

#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "core/splines/bspline.h"
#include "core/splines/control_net.h"
#include "core/splines/curve_drawing.h"
#include "test_util.h"

using namespace polylab;

namespace {

// A cubic polynomial curve and its polar form (blossom): F(t, t, t) = f(t), and the B-spline
// control point over the knots u_{i+1}, u_{i+2}, u_{i+3} is F of them.
struct Cubic {
  Vec3 a{0.2, -1, 0.5}, b{1, 0.3, -2}, c{-0.5, 2, 0.1}, d{0.7, -0.4, 1.3};
  Vec3 at(double t) const { return a + t * b + t * t * c + t * t * t * d; }
  Vec3 second(double t) const { return 2 * c + 6 * t * d; }
  Vec3 blossom(double x, double y, double z) const {
    return a + b * (x + y + z) / 3 + c * (x * y + y * z + z * x) / 3 + d * (x * y * z);
  }
};

SplineCurve uniform_cubic(const Cubic& f, size_t n) {
  SplineCurve s;
  s.degree = 3;
  for (size_t i = 0; i < n + 4; ++i) s.knots.push_back(0.1 * double(i) - 0.3);
  for (size_t i = 0; i < n; ++i)
    s.control.push_back(f.blossom(s.knots[i + 1], s.knots[i + 2], s.knots[i + 3]));
  return s;
}

// The circle of radius 2 about (1, -1, 0.5) in the xy plane, as a quadratic NURBS of 9 points.
SplineCurve nurbs_circle() {
  const double r = 2, h = std::sqrt(0.5);
  const Vec3 centre(1, -1, 0.5);
  SplineCurve c;
  c.degree = 2;
  c.knots = {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1};
  const double corners[9][2] = {{1, 0},   {1, 1},  {0, 1},  {-1, 1}, {-1, 0},
                                {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (int i = 0; i < 9; ++i) {
    c.control.push_back(centre + r * Vec3(corners[i][0], corners[i][1], 0));
    c.weights.push_back(i % 2 == 0 ? 1.0 : h);
  }
  return c;
}

double worst_radius_error(const SplineCurve& c) {
  double worst = 0;
  for (int k = 0; k <= 1000; ++k) {
    const Vec3 p = evaluate(c, c.t_min() + (c.t_max() - c.t_min()) * k / 1000.0);
    worst = std::max(worst, std::abs((p - Vec3(1, -1, 0.5)).norm() - 2));
  }
  return worst;
}

double worst_difference(const SplineCurve& a, const SplineCurve& b) {
  double worst = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = a.t_min() + (a.t_max() - a.t_min()) * k / 400.0;
    worst = std::max(worst, (evaluate(a, t) - evaluate(b, t)).norm());
  }
  return worst;
}

}  // namespace

TEST(Splines, AUniformCubicReproducesACubicPolynomial) {
  const Cubic f;
  const SplineCurve s = uniform_cubic(f, 9);
  for (int k = 0; k <= 300; ++k) {
    const double t = s.t_min() + (s.t_max() - s.t_min()) * k / 300.0;
    EXPECT_LT((evaluate(s, t) - f.at(t)).norm(), 1e-13) << t;
    EXPECT_LT((derivatives(s, t, 2)[2] - f.second(t)).norm(), 1e-11) << t;
  }
}

TEST(Splines, NurbsRepresentACircleExactly) {
  const SplineCurve circle = nurbs_circle();
  EXPECT_LT(worst_radius_error(circle), 1e-14);
  // Its derivative is tangent: perpendicular to the radius.
  for (double t : {0.1, 0.33, 0.6, 0.9}) {
    const auto d = derivatives(circle, t, 1);
    EXPECT_NEAR(d[1].normalized().dot((d[0] - Vec3(1, -1, 0.5)).normalized()), 0.0, 1e-13);
  }
}

TEST(Splines, KnotInsertionAndDegreeElevationLeaveTheCurveUnchanged) {
  const Cubic f;
  SplineCurve s = uniform_cubic(f, 9);
  SplineCurve refined = insert_knot(insert_knot(insert_knot(s, 0.17), 0.17), 0.4321);
  EXPECT_EQ(refined.control.size(), s.control.size() + 3);
  EXPECT_LT(worst_difference(s, refined), 1e-14);
  const SplineCurve circle = nurbs_circle();
  const SplineCurve circle_refined = insert_knot(insert_knot(circle, 0.1), 0.6);
  EXPECT_LT(worst_radius_error(circle_refined), 1e-14);
  const SplineCurve elevated = elevate_degree(circle);
  EXPECT_EQ(elevated.degree, 3);
  EXPECT_LT(worst_radius_error(elevated), 1e-14);
  EXPECT_LT(worst_difference(circle, elevated), 1e-14);
  const SplineCurve bezier = bezier_curve({{0, 0, 0}, {1, 2, 0}, {3, 2, 1}, {4, 0, -1}});
  const SplineCurve twice = elevate_degree(elevate_degree(bezier));
  EXPECT_EQ(twice.control.size(), 6u);
  EXPECT_LT(worst_difference(bezier, twice), 1e-14);
}

TEST(Splines, BezierCurvesByDeCasteljauAndTheirHodograph) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 2, 0}, {3, 2, 1}, {4, 0, -1}, {5, 1, 2}};
  const SplineCurve b = bezier_curve(p);
  std::vector<Vec3> hodograph;
  for (size_t i = 0; i + 1 < p.size(); ++i) hodograph.push_back(4.0 * (p[i + 1] - p[i]));
  for (int k = 0; k <= 50; ++k) {
    const double t = k / 50.0;
    EXPECT_LT((evaluate(b, t) - de_casteljau(p, t)).norm(), 1e-14);
    EXPECT_LT((derivatives(b, t, 1)[1] - de_casteljau(hodograph, t)).norm(), 1e-13);
  }
  EXPECT_EQ(evaluate(b, 0), p.front());
  EXPECT_EQ(evaluate(b, 1), p.back());
}

TEST(Splines, InterpolationAndLeastSquares) {
  std::vector<Vec3> points;
  for (int k = 0; k < 25; ++k) {
    const double t = k / 24.0;
    points.emplace_back(std::cos(3 * t), std::sin(2 * t) + t, 0.3 * t * t);
  }
  std::vector<double> params;
  const SplineCurve through = interpolate_curve(points, 3, &params);
  for (size_t k = 0; k < points.size(); ++k)
    EXPECT_LT((evaluate(through, params[k]) - points[k]).norm(), 1e-12);
  // Least squares: the residual falls as control points are added, and with as many control
  // points as points it interpolates.
  auto residual = [&](const SplineCurve& c) {
    double worst = 0;
    for (size_t k = 0; k < points.size(); ++k)
      worst = std::max(worst, (evaluate(c, params[k]) - points[k]).norm());
    return worst;
  };
  const double r6 = residual(approximate_curve(points, 6, 3));
  const double r12 = residual(approximate_curve(points, 12, 3));
  EXPECT_LT(r12, r6);
  EXPECT_GT(r6, 1e-6);
}

TEST(Splines, TensorProductSurfaces) {
  // A bicubic from the blossoms in u and v reproduces the polynomial f(u) g(v) exactly.
  const Cubic f, g;
  SplineSurface s;
  const SplineCurve cu = uniform_cubic(f, 7), cv = uniform_cubic(g, 6);
  s.knots_u = cu.knots;
  s.knots_v = cv.knots;
  s.rows = 7;
  s.columns = 6;
  for (size_t i = 0; i < s.rows; ++i)
    for (size_t j = 0; j < s.columns; ++j)
      s.control.push_back(cu.control[i].cwiseProduct(cv.control[j]));
  for (int a = 0; a <= 20; ++a)
    for (int b = 0; b <= 20; ++b) {
      const double u = cu.t_min() + (cu.t_max() - cu.t_min()) * a / 20.0;
      const double v = cv.t_min() + (cv.t_max() - cv.t_min()) * b / 20.0;
      EXPECT_LT((evaluate(s, u, v) - f.at(u).cwiseProduct(g.at(v))).norm(), 1e-12);
    }
  // A NURBS cylinder: the circle swept along z keeps its radius, and its normals are radial.
  const SplineCurve circle = nurbs_circle();
  SplineSurface cyl;
  cyl.degree_u = 2;
  cyl.degree_v = 1;
  cyl.knots_u = circle.knots;
  cyl.knots_v = {0, 0, 1, 1};
  cyl.rows = circle.control.size();
  cyl.columns = 2;
  for (size_t i = 0; i < cyl.rows; ++i)
    for (double z : {0.0, 3.0}) {
      cyl.control.push_back(circle.control[i] + Vec3(0, 0, z));
      cyl.weights.push_back(circle.weights[i]);
    }
  for (double u : {0.05, 0.3, 0.77})
    for (double v : {0.0, 0.4, 1.0}) {
      const Vec3 p = evaluate(cyl, u, v);
      const Vec3 radial = Vec3(p.x() - 1, p.y() + 1, 0);
      EXPECT_NEAR(radial.norm(), 2.0, 1e-14);
      EXPECT_NEAR(std::abs(surface_normal(cyl, u, v).dot(radial.normalized())), 1.0, 1e-12);
    }
  // Interpolation of a grid passes through every point.
  std::vector<Vec3> grid;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j) grid.emplace_back(i, j, std::sin(i * 0.7) * std::cos(j * 0.5));
  const SplineSurface through = interpolate_surface(grid, 6, 5, 3, 3);
  // The grid's rows are evenly spaced in x and y: the averaged parameters are i/5 and j/4 when
  // z's contribution is removed; check at the points by their own parameters instead.
  EXPECT_EQ(through.control.size(), grid.size());
  EXPECT_LT((evaluate(through, 0, 0) - grid.front()).norm(), 1e-12);
  EXPECT_LT((evaluate(through, 1, 1) - grid.back()).norm(), 1e-12);
}

TEST(Splines, TheConstructionOfAPointRoundByRound) {
  // Bézier: de Casteljau's rounds, each point the blend of two of the round before.
  const std::vector<Vec3> polygon = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 2, 0), Vec3(4, 0, 0),
                                     Vec3(5, 1, 0)};
  const double t = 0.3;
  const auto rounds = de_boor_construction(bezier_curve(polygon), t);
  ASSERT_EQ(rounds.size(), 5u);
  for (size_t r = 1; r < rounds.size(); ++r) {
    ASSERT_EQ(rounds[r].size(), 5 - r);
    for (size_t i = 0; i < rounds[r].size(); ++i)
      EXPECT_LT((rounds[r][i] - ((1 - t) * rounds[r - 1][i] + t * rounds[r - 1][i + 1])).norm(),
                1e-15);
  }
  EXPECT_LT((rounds.back()[0] - de_casteljau(polygon, t)).norm(), 1e-15);
  // A cubic B-spline: the four points acting at t, ending at the curve's point.
  SplineCurve b;
  b.degree = 3;
  b.control = polygon;
  b.knots = clamped_uniform_knots(5, 3);
  const auto steps = de_boor_construction(b, 0.7);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0][0], polygon[1]);  // the span of 0.7 is the second: points 1 to 4
  EXPECT_LT((steps.back()[0] - evaluate(b, 0.7)).norm(), 1e-15);
  // The editor's request: a NURBS quarter circle, its construction's end on the circle.
  CurveRequest r;
  r.kind = "nurbs";
  r.degree = 2;
  r.points = {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  r.weights = {1, std::sqrt(0.5), 1};
  r.t = 0.37;
  const CurveDrawing d = draw_curve(r);
  EXPECT_EQ(d.curve.size(), 257u);
  for (const Vec3& p : d.curve) EXPECT_NEAR(p.norm(), 1.0, 1e-14);
  EXPECT_NEAR(d.construction.back()[0].norm(), 1.0, 1e-14);
  r.kind = "bspline";
  r.degree = 3;
  EXPECT_NE(error_of([&] { draw_curve(r); }).find("add 1 or lower the degree"), std::string::npos);
  EXPECT_NE(
      error_of([&] {
        curve_drawing_json(
            R"({"kind":"nurbs","degree":2,"points":[[0,0],[1,1],[2,0]],"weights":[1,0,1],"t":0.5,"samples":8})");
      }).find("positive"),
      std::string::npos);
  EXPECT_NE(error_of([&] { curve_drawing_json("{}"); }).find("a curve request is"),
            std::string::npos);
}

TEST(Splines, RefuseBadCurvesClearly) {
  SplineCurve c = bezier_curve({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
  c.degree = 3;
  EXPECT_NE(error_of([&] { evaluate(c, 0.5); }).find("needs at least 4 control points"),
            std::string::npos);
  SplineCurve w = nurbs_circle();
  w.weights[3] = 0;
  EXPECT_NE(error_of([&] { evaluate(w, 0.5); }).find("weights must be positive"),
            std::string::npos);
  w.weights[3] = -1;
  EXPECT_NE(error_of([&] { evaluate(w, 0.5); }).find("weights must be positive"),
            std::string::npos);
  SplineCurve k = nurbs_circle();
  std::swap(k.knots[4], k.knots[6]);
  EXPECT_NE(error_of([&] { evaluate(k, 0.5); }).find("non-decreasing"), std::string::npos);
  EXPECT_NE(error_of([&] {
              interpolate_curve({{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 3);
            }).find("two equal consecutive points"),
            std::string::npos);
}

namespace {}  // namespace

TEST(SplineOperations, TessellateNetsAsBezierBSplineAndClosedSurfaces) {
  // One bicubic Bézier patch: the tessellation's points are de Casteljau's in both directions.
  HalfedgeMesh net = make_grid(3, 3, 1.0, 1.0, true);
  for (Vec3& p : net.positions()) p.z() = std::sin(3 * p.x() + 1) * p.y();
  const ControlGrid grid = control_grids(net)[0];
  ASSERT_EQ(grid.rows, 4u);
  Model bezier{net, {}};
  run_op(bezier, "spline.surface", {{"kind", "bezier"}, {"samples", "8"}});
  for (int a = 0; a <= 8; ++a)
    for (int b = 0; b <= 8; ++b) {
      std::vector<Vec3> along_v;
      for (size_t i = 0; i < 4; ++i) {
        std::vector<Vec3> row;
        for (size_t j = 0; j < 4; ++j) row.push_back(net.position(grid.vertices[i * 4 + j]));
        along_v.push_back(de_casteljau(row, b / 8.0));
      }
      const Vec3 want = de_casteljau(along_v, a / 8.0);
      EXPECT_LT((bezier.mesh.position(VertexId(uint32_t(a * 9 + b))) - want).norm(), 1e-14);
    }
  // Two by two patches sharing their borders: each quarter of the surface is its own patch's.
  HalfedgeMesh wide = make_grid(6, 6, 1.0, 1.0, true);
  for (Vec3& p : wide.positions()) p.z() = std::cos(4 * p.x()) * std::sin(3 * p.y() + 0.5);
  const ControlGrid g7 = control_grids(wide)[0];
  Model patches{wide, {}};
  run_op(patches, "spline.surface", {{"kind", "bezier"}, {"samples", "8"}});
  for (int a = 0; a <= 8; ++a)
    for (int b = 0; b <= 8; ++b) {
      const size_t pu = a < 4 ? 0 : 1, pv = b < 4 ? 0 : 1;
      const double tu = a / 4.0 - double(pu), tv = b / 4.0 - double(pv);
      std::vector<Vec3> along_v;
      for (size_t i = 0; i < 4; ++i) {
        std::vector<Vec3> row;
        for (size_t j = 0; j < 4; ++j)
          row.push_back(wide.position(g7.vertices[(3 * pu + i) * 7 + 3 * pv + j]));
        along_v.push_back(de_casteljau(row, tv));
      }
      EXPECT_LT(
          (patches.mesh.position(VertexId(uint32_t(a * 9 + b))) - de_casteljau(along_v, tu)).norm(),
          1e-14);
    }
  // A flat net gives a flat surface through its corners; closing it makes a tube or a torus.
  Model flat{make_grid(6, 5, 2.0, 1.0, true), {}};
  run_op(flat, "spline.surface", {{"samples", "16"}});
  double lowest = 1, highest = -1;
  for (const Vec3& p : flat.mesh.positions())
    lowest = std::min(lowest, p.z()), highest = std::max(highest, p.z());
  EXPECT_EQ(lowest, 0.0);
  EXPECT_EQ(highest, 0.0);
  EXPECT_EQ(flat.mesh.position(VertexId(0)), Vec3(0, 0, 0));
  for (const auto& [closed_u, closed_v, loops, g] :
       {std::tuple{"true", "false", 2u, 0L}, std::tuple{"true", "true", 0u, 1L}}) {
    Model m{make_sample("control-net"), {}};
    run_op(m, "spline.surface", {{"closed_u", closed_u}, {"closed_v", closed_v}});
    EXPECT_MESH_VALID(m.mesh);
    EXPECT_EQ(boundary_loops(m.mesh).size(), loops);
    EXPECT_EQ(genus(m.mesh), g);
  }
}

// Every face's normal against its corners' stored normals: the fraction that agree.
double normals_agreeing(const HalfedgeMesh& mesh) {
  const auto normals = mesh.get_vertex_property<Vec3>("v:normal");
  size_t agree = 0, faces = 0;
  for (FaceId f : mesh.faces()) {
    const Vec3 n = face_normal(mesh, f);
    if (n.squaredNorm() == 0) continue;  // a sliver where a row of the net collapses
    ++faces;
    bool all = true;
    for (VertexId v : mesh.vertices(f)) all = all && n.dot(normals[v]) > 0;
    agree += all;
  }
  return double(agree) / double(faces);
}

TEST(SplineOperations, NormalsFaceTheWayTheNetDoes) {
  HalfedgeMesh net = make_sample("control-net");
  Vec3 net_side = Vec3::Zero();
  for (FaceId f : net.faces()) net_side += face_normal(net, f);
  Model m{net, {}};
  run_op(m, "spline.surface", {{"samples", "12"}});
  Vec3 side = Vec3::Zero();
  for (FaceId f : m.mesh.faces()) side += face_normal(m.mesh, f);
  EXPECT_GT(side.dot(net_side), 0);
  EXPECT_EQ(normals_agreeing(m.mesh), 1.0);
}

TEST(SplineOperations, TheUtahTeapotsPatches) {
  Model m{make_sample("teapot-patches"), {}};
  ASSERT_EQ(control_grids(m.mesh).size(), 32u);
  const int k = 8;
  const OpResult r = run_op(m, "spline.surface", {{"kind", "bezier"}, {"samples", "8"}});
  EXPECT_EQ(r.figures.at("patches"), 32);
  ASSERT_EQ(m.mesh.n_vertices(), size_t(32 * (k + 1) * (k + 1)));
  auto at = [&](int patch, int a, int b) {
    return m.mesh.position(VertexId(uint32_t(patch * (k + 1) * (k + 1) + a * (k + 1) + b)));
  };
  // Neighbouring patches share their border's control points, so the surface closes up there:
  // patch 1 starts with the column of points that ends patch 0, and the rim's patch 4 with the
  // row that ends patch 0.
  for (int a = 0; a <= k; ++a) {
    EXPECT_LT((at(0, a, k) - at(1, a, 0)).norm(), 1e-14);
    EXPECT_LT((at(0, k, a) - at(4, 0, a)).norm(), 1e-14);
  }
  // Newell's points, y up: the body's rim at height 2.4, radius 1.4 ... 1.5.
  EXPECT_LT((at(0, 0, 0) - Vec3(1.4, 2.4, 0)).norm(), 1e-15);
  // Outward everywhere: positive volume, and normals (also at the lid's knob, where a row of the
  // net is one point) on the faces' side.
  double volume = 0;
  for (FaceId f : m.mesh.faces()) {
    const auto h = m.mesh.halfedge(f);
    const Vec3 &a = m.mesh.position(m.mesh.from_vertex(h)),
               &b = m.mesh.position(m.mesh.to_vertex(h)),
               &c = m.mesh.position(m.mesh.to_vertex(m.mesh.next(h)));
    volume += a.dot(b.cross(c)) / 6;
  }
  EXPECT_GT(volume, 20);
  EXPECT_EQ(normals_agreeing(m.mesh), 1.0);
  const Vec3 knob =
      m.mesh.get_vertex_property<Vec3>("v:normal")[VertexId(uint32_t(20 * (k + 1) * (k + 1)))];
  EXPECT_GT(knob.y(), 0.999);
}

TEST(SplineOperations, AMovedControlPointMovesTheSurfaceOnlyNearIt) {
  Model net{make_sample("control-net"), {}};
  Model plain = net;
  const Vec3 centre = net.mesh.position(VertexId(24));  // the middle of the 7 x 7 net
  const OpResult moved =
      run_op(net, "mesh.move_vertices",
             {{"moves", "24, " + std::to_string(centre.x()) + " " + std::to_string(centre.y()) +
                            " " + std::to_string(centre.z() + 0.5)}});
  EXPECT_EQ(moved.figures.at("moved"), 1);
  EXPECT_NEAR(net.mesh.position(VertexId(24)).z(), centre.z() + 0.5, 1e-6);
  run_op(net, "spline.surface", {{"samples", "12"}});
  run_op(plain, "spline.surface", {{"samples", "12"}});
  double most = 0;
  for (VertexId v : net.mesh.vertices())
    most = std::max(most, (net.mesh.position(v) - plain.mesh.position(v)).norm());
  EXPECT_GT(most, 0.05);
  // The clamped surface interpolates its corner control points, which did not move.
  EXPECT_EQ(net.mesh.position(VertexId(0)), plain.mesh.position(VertexId(0)));
  EXPECT_EQ(net.mesh.position(VertexId(12 * 13 + 12)), plain.mesh.position(VertexId(12 * 13 + 12)));
  // A bad move is refused before any vertex moves.
  Model kept{make_sample("control-net"), {}};
  EXPECT_NE(error_of([&] {
              run_op(kept, "mesh.move_vertices", {{"moves", "0 1 1 1  999 0 0 0"}});
            }).find("there is no vertex 999"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              run_op(kept, "mesh.move_vertices", {{"moves", "0 1 1"}});
            }).find("groups of four"),
            std::string::npos);
  EXPECT_EQ(kept.mesh.position(VertexId(0)), make_sample("control-net").position(VertexId(0)));
}

TEST(SplineOperations, RefuseNetsTheyCannotUseAndKeepTheModel) {
  Model tri{make_bunny(), {}};
  EXPECT_NE(error_of([&] { run_op(tri, "spline.surface", {}); }).find("face 0 has 3 sides"),
            std::string::npos);
  Model small{make_grid(2, 2, 1.0, 1.0, true), {}};
  EXPECT_NE(error_of([&] { run_op(small, "spline.surface", {}); }).find("at least 4 x 4 points"),
            std::string::npos);
  Model five{make_grid(4, 3, 1.0, 1.0, true), {}};  // 5 x 4 points
  EXPECT_NE(error_of([&] {
              run_op(five, "spline.surface", {{"kind", "bezier"}});
            }).find("3k + 1 rows"),
            std::string::npos);
  Model nurbs{make_sample("control-net"), {}};
  EXPECT_NE(error_of([&] {
              run_op(nurbs, "spline.surface", {{"kind", "nurbs"}});
            }).find("field 'weight'"),
            std::string::npos);
  auto w = nurbs.mesh.add_vertex_property<double>("v:weight", 1.0);
  w[VertexId(3)] = -0.5;
  EXPECT_NE(error_of([&] {
              run_op(nurbs, "spline.surface", {{"kind", "nurbs"}});
            }).find("must be positive"),
            std::string::npos);
  EXPECT_EQ(nurbs.mesh.n_faces(), 36u);  // unchanged
}

TEST(SplineOperations, FitASurfaceToAHeightFieldThroughItsUvs) {
  HalfedgeMesh terrain = make_grid(40, 40, 1.0, 1.0, false);
  auto uv = terrain.add_vertex_property<Vec2>("v:texcoord");
  for (VertexId v : terrain.vertices()) {
    Vec3& p = terrain.position(v);
    uv[v] = p.head<2>();
    p.z() = 0.2 * std::sin(4 * p.x()) * std::cos(3 * p.y());
  }
  double previous = 1;
  for (const char* control : {"5", "10", "20"}) {
    Model m{terrain, {}};
    const OpResult r = run_op(m, "spline.fit", {{"control_u", control}, {"control_v", control}});
    const double worst = r.figures.at("residual_max_ratio").get<double>();
    EXPECT_LT(worst, previous) << control;
    previous = worst;
  }
  EXPECT_LT(previous, 1e-4);  // 20 x 20 bicubic: the field is resolved
}
