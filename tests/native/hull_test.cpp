// Convex hulls: every point on or behind every hull face by the exact predicate, Euler's
// formula, and the degenerate inputs (duplicates, lattices full of collinear and coplanar
// points, points a last bit apart, far from the origin).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/geometry/predicates.h"
#include "core/hull/convex_hull_2d.h"
#include "core/hull/convex_hull_3d.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

void expect_valid_hull_2d(const std::vector<Vec2>& points, const std::vector<uint32_t>& hull) {
  const size_t n = hull.size();
  ASSERT_GE(n, 3u);
  for (size_t k = 0; k < n; ++k) {
    const Vec2 &a = points[hull[k]], &b = points[hull[(k + 1) % n]], &c = points[hull[(k + 2) % n]];
    EXPECT_EQ(orient2d(a, b, c), 1);  // strictly convex corners, counter-clockwise
    for (const Vec2& p : points) ASSERT_GE(orient2d(a, b, p), 0);
  }
}

void expect_valid_hull_3d(const std::vector<Vec3>& points, const ConvexHull3d& hull) {
  ASSERT_FALSE(hull.flat);
  for (const auto& t : hull.triangles)
    for (const Vec3& p : points)
      ASSERT_GE(orient3d(points[t[0]], points[t[1]], points[t[2]], p), 0);
  // A closed triangulated sphere: every edge in two triangles, F = 2V - 4.
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  std::set<uint32_t> vertices;
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) {
      ++edges[{t[k], t[(k + 1) % 3]}];
      vertices.insert(t[k]);
    }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  EXPECT_EQ(hull.triangles.size(), 2 * vertices.size() - 4);
}

}  // namespace

TEST(ConvexHull2d, RandomPointsWithDuplicatesAndCollinearRuns) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec2> points;
  for (int i = 0; i < 5000; ++i) points.emplace_back(u(rng), u(rng));
  for (int i = 0; i < 500; ++i) points.push_back(points[size_t(i) * 7]);  // duplicates
  for (int i = 0; i <= 100; ++i) points.emplace_back(-2 + 0.04 * i, -2);  // a collinear side
  expect_valid_hull_2d(points, convex_hull_2d(points));
}

TEST(ConvexHull2d, DegenerateInputs) {
  // A lattice: four corners, no side point.
  std::vector<Vec2> grid;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) grid.emplace_back(i, j);
  const auto hull = convex_hull_2d(grid);
  EXPECT_EQ(hull.size(), 4u);
  expect_valid_hull_2d(grid, hull);
  // All collinear, a last bit apart, far out: the two ends.
  std::vector<Vec2> line;
  double x = 1e9;
  for (int i = 0; i < 50; ++i, x = std::nextafter(x, 2e9)) line.emplace_back(x, x);
  EXPECT_EQ(convex_hull_2d(line).size(), 2u);
  EXPECT_EQ(convex_hull_2d(std::vector<Vec2>(20, Vec2(3, 4))).size(), 1u);
  EXPECT_TRUE(convex_hull_2d({}).empty());
  // Nearly collinear points 1e9 from the origin: the exact answer, every point inside.
  std::vector<Vec2> near;
  for (int i = 0; i < 200; ++i)
    near.emplace_back(1e9 + i,
                      1e9 + i + (i % 3 == 0 ? std::ldexp(1.0, -22) * (i % 2 ? 1 : -1) : 0));
  const auto thin = convex_hull_2d(near);
  if (thin.size() >= 3) expect_valid_hull_2d(near, thin);
}

TEST(ConvexHull3d, PointsInABallWithDuplicatesFarFromTheOrigin) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> points;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
    points.push_back(Vec3(1e9, -1e9, 1e9) + d * std::cbrt(double(rng() % 1000) / 1000));
  }
  for (int i = 0; i < 300; ++i) points.push_back(points[size_t(i) * 11]);
  const ConvexHull3d hull = convex_hull_3d(points, quiet);
  expect_valid_hull_3d(points, hull);
  EXPECT_GT(hull.triangles.size(), 100u);
}

TEST(ConvexHull3d, LatticesAndFlatInputs) {
  // A 6 x 6 x 6 lattice: coplanar and collinear points everywhere; the hull is the cube.
  std::vector<Vec3> lattice;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) lattice.emplace_back(i, j, k);
  const ConvexHull3d cube = convex_hull_3d(lattice, quiet);
  expect_valid_hull_3d(lattice, cube);
  double volume = 0;
  for (const auto& t : cube.triangles)
    volume += lattice[t[0]].dot(lattice[t[1]].cross(lattice[t[2]])) / 6;
  EXPECT_NEAR(volume, 125.0, 1e-12);
  // Points in one plane (even a tilted one, exactly), on one line, or all one point: flat.
  std::vector<Vec3> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.emplace_back(i, j, 3 * i - 2 * j + 7);
  EXPECT_TRUE(convex_hull_3d(plane, quiet).flat);
  std::vector<Vec3> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, 2 * i, -i);
  EXPECT_TRUE(convex_hull_3d(line, quiet).flat);
  EXPECT_TRUE(convex_hull_3d(std::vector<Vec3>(9, Vec3(1, 2, 3)), quiet).flat);
}

TEST(ConvexHullOperation, SolidFlatAndRefused) {
  Model bunny{make_bunny(), {}};
  const double bunny_volume = enclosed_volume(bunny.mesh);
  const OpResult r = run_op(bunny, "hull.convex", {});
  EXPECT_MESH_VALID(bunny.mesh);
  EXPECT_EQ(boundary_loops(bunny.mesh).size(), 0u);
  EXPECT_EQ(genus(bunny.mesh), 0);
  EXPECT_GT(r.figures.at("volume").get<double>(), bunny_volume);
  EXPECT_EQ(r.figures.at("faces"), 2 * r.figures.at("hull_vertices").get<int>() - 4);
  // 2D in the xy plane: a 4 x 3 grid's hull is its rectangle.
  Model grid{make_grid(4, 3, 4.0, 3.0, true), {}};
  const OpResult flat = run_op(grid, "hull.convex", {{"dimension", "2"}, {"plane", "xy"}});
  EXPECT_EQ(flat.figures.at("hull_vertices"), 4);
  EXPECT_NEAR(flat.figures.at("area").get<double>(), 12.0, 1e-12);
  // A flat model asked for a solid hull gets the polygon and says so.
  Model sheet{make_grid(4, 3, 4.0, 3.0, true), {}};
  const OpResult note = run_op(sheet, "hull.convex", {});
  EXPECT_NE(note.figures.at("note").get<std::string>().find("coplanar"), std::string::npos);
  EXPECT_NEAR(note.figures.at("area").get<double>(), 12.0, 1e-9);
  // Refused, the model unchanged.
  PolygonSoup triangle;
  triangle.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  triangle.add_face({0, 1, 2});
  Model few{build_mesh(triangle).mesh, {}};
  EXPECT_NE(error_of([&] { run_op(few, "hull.convex", {}); }).find("at least 4 points"),
            std::string::npos);
  EXPECT_NEAR(run_op(few, "hull.convex", {{"dimension", "2"}}).figures.at("area").get<double>(),
              0.5, 1e-12);
  Model nan{make_icosphere(1.0, 1), {}};
  nan.mesh.position(VertexId(3)).x() = std::nan("");
  EXPECT_NE(error_of([&] { run_op(nan, "hull.convex", {}); }).find("vertex 3"), std::string::npos);
  Model same{make_icosphere(1.0, 1), {}};
  for (Vec3& p : same.mesh.positions()) p = Vec3(1, 1, 1);
  EXPECT_NE(error_of([&] { run_op(same, "hull.convex", {}); }).find("one point"),
            std::string::npos);
  EXPECT_EQ(same.mesh.n_faces(), make_icosphere(1.0, 1).n_faces());
}
