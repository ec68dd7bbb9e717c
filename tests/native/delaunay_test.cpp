// 2D Delaunay: every triangle passes the exact empty-circle test against every point, the
// counts match Euler's formula, and degenerate inputs (cocircular lattices, duplicates,
// collinear points, 1e9 offsets) give valid triangulations or clear refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/delaunay/delaunay_2d.h"
#include "core/geometry/predicates.h"
#include "core/geometry/random.h"
#include "test_util.h"

using namespace polylab;

namespace {

Progress quiet;

// Checks a triangulation of the points: counter-clockwise triangles, each edge in at most two
// triangles and inner edges in two opposite ones, no point strictly inside any circumcircle,
// T = 2n - h - 2 for n vertices and h boundary edges, and every distinct point used.
void expect_delaunay(const std::vector<Vec2>& points, const Delaunay2d& d) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  std::set<uint32_t> used;
  for (const auto& t : d.triangles) {
    ASSERT_EQ(orient2d(points[t[0]], points[t[1]], points[t[2]]), 1);
    for (int k = 0; k < 3; ++k) {
      const std::pair<uint32_t, uint32_t> edge{t[k], t[(k + 1) % 3]};
      ASSERT_EQ(++edges[edge], 1);
      used.insert(t[k]);
    }
  }
  size_t boundary = 0;
  for (const auto& [e, count] : edges) boundary += edges.count({e.second, e.first}) == 0;
  EXPECT_EQ(d.triangles.size(), 2 * used.size() - boundary - 2);
  std::set<std::pair<double, double>> distinct;
  for (const Vec2& p : points) distinct.insert({p.x(), p.y()});
  EXPECT_EQ(used.size(), distinct.size());
  EXPECT_EQ(d.duplicates, points.size() - distinct.size());
  if (points.size() > 3000) return;  // the quadratic check on the small cases only
  for (const auto& t : d.triangles)
    for (const Vec2& p : points)
      ASSERT_LE(incircle(points[t[0]], points[t[1]], points[t[2]], p), 0);
}

}  // namespace

TEST(Delaunay2d, RandomPointsFarFromTheOriginWithDuplicates) {
  Random random(1);
  std::vector<Vec2> points;
  for (int i = 0; i < 2000; ++i)
    points.emplace_back(1e9 + random.uniform(-1, 1), -1e9 + random.uniform(-1, 1));
  for (int i = 0; i < 200; ++i) points.push_back(points[size_t(i) * 9]);
  expect_delaunay(points, delaunay_2d(points, quiet));
}

TEST(Delaunay2d, CocircularLatticesAndCollinearRuns) {
  // A lattice: every unit square's four corners are cocircular.
  std::vector<Vec2> grid;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) grid.emplace_back(i, j);
  const Delaunay2d d = delaunay_2d(grid, quiet);
  expect_delaunay(grid, d);
  EXPECT_EQ(d.triangles.size(), 2u * 29 * 29);
  // Points on one circle, and on lines through the middle.
  std::vector<Vec2> circle;
  for (int k = 0; k < 64; ++k)
    circle.emplace_back(std::cos(k * M_PI / 32), std::sin(k * M_PI / 32));
  for (int k = -10; k <= 10; ++k) circle.emplace_back(k * 0.05, 0.0);
  expect_delaunay(circle, delaunay_2d(circle, quiet));
  // Points a last bit apart.
  std::vector<Vec2> close;
  double x = 1.0;
  for (int i = 0; i < 40; ++i, x = std::nextafter(x, 2.0)) {
    close.emplace_back(x, 1.0);
    close.emplace_back(1.0, x);
    close.emplace_back(x, x);
  }
  expect_delaunay(close, delaunay_2d(close, quiet));
}

TEST(Delaunay2d, ManyPoints) {
  Random random(2);
  std::vector<Vec2> points;
  for (int i = 0; i < 100000; ++i) points.emplace_back(random.uniform(), random.uniform());
  const Delaunay2d d = delaunay_2d(points, quiet);
  expect_delaunay(points, d);
}

TEST(Delaunay2d, RefusesWhatHasNoTriangulation) {
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 1}}, quiet);
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, quiet);
            }).find("one line"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { delaunay_2d(std::vector<Vec2>(5, Vec2(1, 2)), quiet); }).find("one place"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 0}, {0, std::nan("")}}, quiet);
            }).find("point 2"),
            std::string::npos);
}
