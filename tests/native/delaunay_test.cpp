// 2D Delaunay: every triangle passes the exact empty-circle test against every point, the
// counts match Euler's formula, and degenerate inputs (cocircular lattices, duplicates,
// collinear points, 1e9 offsets) give valid triangulations or clear refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/delaunay/delaunay_2d.h"
#include "core/delaunay/lawson_trace.h"
#include "core/delaunay/planar_drawing.h"
#include "core/delaunay/voronoi.h"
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
  expect_delaunay(points, delaunay_2d(points, {}, quiet));
}

TEST(Delaunay2d, CocircularLatticesAndCollinearRuns) {
  // A lattice: every unit square's four corners are cocircular.
  std::vector<Vec2> grid;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) grid.emplace_back(i, j);
  const Delaunay2d d = delaunay_2d(grid, {}, quiet);
  expect_delaunay(grid, d);
  EXPECT_EQ(d.triangles.size(), 2u * 29 * 29);
  // Points on one circle, and on lines through the middle.
  std::vector<Vec2> circle;
  for (int k = 0; k < 64; ++k)
    circle.emplace_back(std::cos(k * M_PI / 32), std::sin(k * M_PI / 32));
  for (int k = -10; k <= 10; ++k) circle.emplace_back(k * 0.05, 0.0);
  expect_delaunay(circle, delaunay_2d(circle, {}, quiet));
  // Points a last bit apart.
  std::vector<Vec2> close;
  double x = 1.0;
  for (int i = 0; i < 40; ++i, x = std::nextafter(x, 2.0)) {
    close.emplace_back(x, 1.0);
    close.emplace_back(1.0, x);
    close.emplace_back(x, x);
  }
  expect_delaunay(close, delaunay_2d(close, {}, quiet));
}

TEST(Delaunay2d, ManyPoints) {
  Random random(2);
  std::vector<Vec2> points;
  for (int i = 0; i < 100000; ++i) points.emplace_back(random.uniform(), random.uniform());
  const Delaunay2d d = delaunay_2d(points, {}, quiet);
  expect_delaunay(points, d);
}

TEST(Delaunay2d, RefusesWhatHasNoTriangulation) {
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 1}}, {}, quiet);
            }).find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 1}, {2, 2}, {3, 3}}, {}, quiet);
            }).find("one line"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { delaunay_2d(std::vector<Vec2>(5, Vec2(1, 2)), {}, quiet); }).find("one place"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              delaunay_2d({{0, 0}, {1, 0}, {0, std::nan("")}}, {}, quiet);
            }).find("point 2"),
            std::string::npos);
}

namespace {

// Edges of the triangulation, undirected.
std::set<std::pair<uint32_t, uint32_t>> edges_of(const Delaunay2d& d) {
  std::set<std::pair<uint32_t, uint32_t>> out;
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) out.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return out;
}

}  // namespace

TEST(ConstrainedDelaunay2d, ContainsEverySegmentAndIsDelaunayElsewhere) {
  // Random points, and a closed zigzag of segments through them; plus a segment through
  // three collinear points, which must come out as its two halves.
  Random random(4);
  std::vector<Vec2> points;
  for (int i = 0; i < 1500; ++i) points.emplace_back(random.uniform(-1, 1), random.uniform(-1, 1));
  const uint32_t ring = uint32_t(points.size());
  for (int k = 0; k < 40; ++k) {
    const double angle = 2 * M_PI * k / 40, r = k % 2 ? 0.9 : 0.5;
    points.emplace_back(r * std::cos(angle), r * std::sin(angle));
  }
  const uint32_t line = uint32_t(points.size());
  points.insert(points.end(), {{-0.3, 0.0}, {0.0, 0.0}, {0.3, 0.0}});
  Delaunay2dParams params;
  for (uint32_t k = 0; k < 40; ++k) params.constraints.emplace_back(ring + k, ring + (k + 1) % 40);
  params.constraints.emplace_back(line, line + 2);
  const Delaunay2d d = delaunay_2d(points, params, quiet);
  const auto edges = edges_of(d);
  for (const auto& [a, b] : params.constraints)
    if (a != line) {
      EXPECT_TRUE(edges.count(std::minmax(a, b))) << a << " " << b;
    }
  EXPECT_TRUE(edges.count({line, line + 1}));
  EXPECT_TRUE(edges.count({line + 1, line + 2}));
  // Constrained Delaunay: across every edge that is not a segment, the far vertex is outside
  // the circle; the triangulation is still one of the points' (orientation, Euler).
  std::set<std::pair<uint32_t, uint32_t>> kept;
  for (const auto& [a, b] : params.constraints) kept.insert(std::minmax(a, b));
  kept.insert({line, line + 1});
  kept.insert({line + 1, line + 2});
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> across;
  for (const auto& t : d.triangles) {
    ASSERT_EQ(orient2d(points[t[0]], points[t[1]], points[t[2]]), 1);
    for (int k = 0; k < 3; ++k) across[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
  }
  size_t checked = 0;
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto other = across.find({t[(k + 1) % 3], t[k]});
      if (other == across.end() || kept.count(std::minmax(t[k], t[(k + 1) % 3]))) continue;
      ASSERT_LE(incircle(points[t[0]], points[t[1]], points[t[2]], points[other->second]), 0);
      ++checked;
    }
  EXPECT_GT(checked, 1000u);
  size_t boundary = 0;
  for (const auto& [e, v] : across) boundary += across.count({e.second, e.first}) == 0;
  EXPECT_EQ(d.triangles.size(), 2 * points.size() - boundary - 2);
}

TEST(ConstrainedDelaunay2d, BoundaryLoopsCutAwayTheOutsideAndTheHoles) {
  // A square with a square hole, their sides split into points, and points between them.
  std::vector<Vec2> points;
  Delaunay2dParams params;
  auto loop = [&](double half, int per_side) {
    const uint32_t first = uint32_t(points.size());
    const Vec2 corners[4] = {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
    for (int s = 0; s < 4; ++s)
      for (int k = 0; k < per_side; ++k)
        points.push_back(corners[s] + (corners[(s + 1) % 4] - corners[s]) * double(k) / per_side);
    const uint32_t n = uint32_t(points.size()) - first;
    for (uint32_t k = 0; k < n; ++k)
      params.constraints.emplace_back(first + k, first + (k + 1) % n);
  };
  loop(2.0, 8);
  loop(0.5, 2);
  Random random(6);
  while (points.size() < 600) {
    const Vec2 p(random.uniform(-2, 2), random.uniform(-2, 2));
    if (std::max(std::abs(p.x()), std::abs(p.y())) > 0.55) points.push_back(p);
  }
  // Points outside the outer square too: they are triangulated, then cut away.
  for (int k = 0; k < 20; ++k) points.emplace_back(3.0 * std::cos(k), 3.0 * std::sin(k));
  params.inside_only = true;
  const Delaunay2d d = delaunay_2d(points, params, quiet);
  double area = 0;
  for (const auto& t : d.triangles) {
    const Vec2 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    area += ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / 2;
    const Vec2 centre = (a + b + c) / 3;
    EXPECT_LT(std::max(std::abs(centre.x()), std::abs(centre.y())), 2.0);
    EXPECT_GT(std::max(std::abs(centre.x()), std::abs(centre.y())), 0.5);
  }
  EXPECT_NEAR(area, 16.0 - 1.0, 1e-12);
}

TEST(ConstrainedDelaunay2d, CrossingSegmentsAreRefused) {
  const std::vector<Vec2> points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 2}, {0.5, -1}};
  Delaunay2dParams params;
  params.constraints = {{0, 2}, {1, 3}};
  EXPECT_NE(error_of([&] { delaunay_2d(points, params, quiet); }).find("cross"), std::string::npos);
}

namespace {}  // namespace

TEST(DelaunayOperation, ATerrainKeepsItsHeightsAndABoundaryItsHoles) {
  // A scanned terrain: points of a height field, jittered, no faces. Seen in xy, the surface
  // runs through every point at its height and faces up.
  Random random(8);
  PolygonSoup cloud;
  for (int i = 0; i < 3000; ++i) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1);
    cloud.positions.emplace_back(x, y, 0.3 * std::sin(3 * x) * std::cos(2 * y));
  }
  Model terrain{build_mesh(cloud).mesh, {}};
  const OpResult r = run_op(terrain, "delaunay.triangulate", {{"plane", "xy"}});
  EXPECT_MESH_VALID(terrain.mesh);
  EXPECT_EQ(terrain.mesh.n_vertices(), 3000u);
  EXPECT_EQ(boundary_loops(terrain.mesh).size(), 1u);
  for (VertexId v : terrain.mesh.vertices()) {
    const Vec3& p = terrain.mesh.position(v);
    EXPECT_EQ(p.z(), 0.3 * std::sin(3 * p.x()) * std::cos(2 * p.y()));
  }
  Vec3 up = Vec3::Zero();
  for (FaceId f : terrain.mesh.faces()) up += face_normal(terrain.mesh, f);
  EXPECT_GT(up.z(), 0);
  EXPECT_EQ(r.figures.at("triangles"), terrain.mesh.n_faces());
  // An annulus of quads retriangulated inside its boundary loops: the hole stays.
  HalfedgeMesh annulus = make_grid(12, 12, 2.0, 2.0, true);
  for (FaceId f : annulus.faces()) {
    const Vec3 c = face_centroid(annulus, f);
    if (std::abs(c.x() - 1) < 0.4 && std::abs(c.y() - 1) < 0.4) annulus.delete_face(f);
  }
  annulus.garbage_collection();
  ASSERT_EQ(boundary_loops(annulus).size(), 2u);
  const double area = surface_area(annulus);
  Model ring{annulus, {}};
  run_op(ring, "delaunay.triangulate", {{"constrain_boundary", "true"}});
  EXPECT_MESH_VALID(ring.mesh);
  EXPECT_TRUE(ring.mesh.is_triangle_mesh());
  EXPECT_EQ(boundary_loops(ring.mesh).size(), 2u);
  EXPECT_NEAR(surface_area(ring.mesh), area, 1e-12);
  // Without a boundary to keep, or with too few points: a clear message, the model kept.
  Model closed{make_icosphere(1.0, 1), {}};
  EXPECT_NE(error_of([&] {
              run_op(closed, "delaunay.triangulate", {{"constrain_boundary", "true"}});
            }).find("no boundary"),
            std::string::npos);
  EXPECT_EQ(closed.mesh.n_faces(), 80u);
}

TEST(Voronoi, CellsAreConvexHoldTheirSitesAndTileTheBox) {
  Random random(9);
  std::vector<Vec2> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(random.uniform(), random.uniform());
  // A lattice corner too: cocircular points, where neighbouring circumcentres coincide.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) points.emplace_back(1.2 + 0.1 * i, 0.1 * j);
  const Vec2 lo(-0.1, -0.1), hi(1.8, 1.1);
  const VoronoiCells cells = voronoi_cells(points, delaunay_2d(points, {}, quiet), lo, hi);
  EXPECT_EQ(cells.cells.size(), points.size());
  double area = 0;
  for (size_t c = 0; c < cells.cells.size(); ++c) {
    const auto& cell = cells.cells[c];
    const Vec2& site = points[cells.site[c]];
    for (size_t k = 0; k < cell.size(); ++k) {
      const Vec2 &p = cells.vertices[cell[k]], &q = cells.vertices[cell[(k + 1) % cell.size()]],
                 &r = cells.vertices[cell[(k + 2) % cell.size()]];
      const Vec2 e = q - p, f = r - q, s = site - p;
      EXPECT_GE(e.x() * f.y() - e.y() * f.x(), -1e-12);  // convex, counter-clockwise
      // The site inside (edges between circumcentres that rounding keeps apart are tiny).
      if (e.norm() > 1e-9) {
        EXPECT_GT(e.x() * s.y() - e.y() * s.x(), 0);
      }
      area += (p.x() * q.y() - q.x() * p.y()) / 2;
      EXPECT_TRUE(p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y());
    }
  }
  EXPECT_NEAR(area, (hi - lo).prod(), 1e-9);
}

TEST(Voronoi, TheOperationTilesThePlaneOfAScan) {
  Model scan{make_sample("scan-torus"), {}};
  const size_t sites = scan.mesh.n_vertices();
  const OpResult r = run_op(scan, "delaunay.voronoi", {});
  EXPECT_MESH_VALID(scan.mesh);
  EXPECT_EQ(r.figures.at("cells"), sites);
  EXPECT_EQ(connected_components(scan.mesh).info.size(), 1u);
  EXPECT_EQ(boundary_loops(scan.mesh).size(), 1u);
}

namespace {

// The finished Lawson trace as a triangulation, its duplicate points counted.
Delaunay2d lawson_result(const std::vector<Vec2>& points) {
  const LawsonTrace trace = lawson_trace(points, SIZE_MAX);
  Delaunay2d d{trace.triangles, 0};
  for (const LawsonEvent& e : trace.events) d.duplicates += e.kind == LawsonEvent::kDuplicate;
  return d;
}

// Triangles as sets of corners, whatever corner they start at, and whichever of the points at
// one place they use (by the first of them).
std::set<std::array<uint32_t, 3>> triangle_set(const std::vector<Vec2>& points,
                                               const Delaunay2d& d) {
  std::map<std::pair<double, double>, uint32_t> first;
  for (uint32_t i = 0; i < points.size(); ++i)
    first.emplace(std::pair{points[i].x(), points[i].y()}, i);
  std::set<std::array<uint32_t, 3>> out;
  for (auto t : d.triangles) {
    for (uint32_t& i : t) i = first.at({points[i].x(), points[i].y()});
    std::sort(t.begin(), t.end());
    out.insert(t);
  }
  return out;
}

}  // namespace

TEST(LawsonTrace, EndsDelaunayOnDegenerateInputs) {
  Random random(11);
  std::vector<Vec2> far;
  for (int i = 0; i < 500; ++i)
    far.emplace_back(1e9 + random.uniform(-1, 1), -1e9 + random.uniform(-1, 1));
  for (int i = 0; i < 50; ++i) far.push_back(far[size_t(i) * 7]);
  expect_delaunay(far, lawson_result(far));
  // The same triangles as the cavity insertion, for points in general position.
  EXPECT_EQ(triangle_set(far, lawson_result(far)), triangle_set(far, delaunay_2d(far, {}, quiet)));

  std::vector<Vec2> grid;  // starts on a line: the first triangle comes late
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j) grid.emplace_back(i, j);
  const Delaunay2d lattice = lawson_result(grid);
  expect_delaunay(grid, lattice);
  EXPECT_EQ(lattice.triangles.size(), 2u * 14 * 14);

  std::vector<Vec2> circle;  // cocircular, with points on a diameter, some on hull edges
  for (int k = 0; k < 48; ++k)
    circle.emplace_back(std::cos(k * M_PI / 24), std::sin(k * M_PI / 24));
  for (int k = -10; k <= 10; ++k) circle.emplace_back(k * 0.05, 0.0);
  circle.emplace_back(0.5, 0.5 * (std::sin(M_PI / 24) + 1));
  expect_delaunay(circle, lawson_result(circle));

  std::vector<Vec2> outward;  // each point outside the hull so far, along a line, then off it
  for (int i = 0; i < 30; ++i) outward.emplace_back(i, i % 3 == 0 ? 0.0 : 0.5 * i);
  expect_delaunay(outward, lawson_result(outward));

  // Points landing on hull edges and on inner edges: the triangles beside split in four.
  const std::vector<Vec2> on_edges{{0, 0}, {4, 0}, {0, 4}, {2, 0}, {2, 2}, {1, 0}, {0, 2}, {1, 1},
                                   {0, 1}, {3, 0}, {1, 2}, {2, 1}, {1, 3}, {3, 1}, {0, 3}};
  const Delaunay2d split = lawson_result(on_edges);
  expect_delaunay(on_edges, split);
  EXPECT_EQ(split.triangles.size(), 16u);

  EXPECT_TRUE(lawson_trace({{0, 0}, {1, 1}, {2, 2}, {0, 0}}, SIZE_MAX).events.empty());
}

TEST(LawsonTrace, EachStepIsTheDecisionItSays) {
  Random random(12);
  std::vector<Vec2> points;
  for (int i = 0; i < 80; ++i) points.emplace_back(random.uniform(), random.uniform());
  points.push_back(points[5]);
  points.emplace_back((points[0] + points[1]) / 2);  // on an edge perhaps, a hull edge perhaps
  const LawsonTrace all = lawson_trace(points, SIZE_MAX);
  size_t placed = 0, flips = 0;
  for (size_t k = 0; k < all.events.size(); ++k) {
    const LawsonEvent& e = all.events[k];
    const LawsonTrace at = lawson_trace(points, k);
    ASSERT_EQ(at.events.size(), all.events.size());
    const auto& t = e.triangle;
    const bool finite =
        t[0] != kInfiniteVertex && t[1] != kInfiniteVertex && t[2] != kInfiniteVertex;
    if (e.kind == LawsonEvent::kFlip) {
      ++flips;
      // The corner across the edge lies in the circle of the triangle with the new point (or
      // beyond the hull edge, for a ghost).
      if (finite) {
        EXPECT_EQ(incircle(points[t[0]], points[t[1]], points[t[2]], points[e.point]), 1);
      }
      continue;
    }
    ++placed;
    // Before a point goes in, the triangulation is the Delaunay triangulation of those in.
    Delaunay2d d{at.triangles, 0};
    for (const auto& x : d.triangles)
      for (uint32_t i : at.inserted)
        ASSERT_LE(incircle(points[x[0]], points[x[1]], points[x[2]], points[i]), 0);
    EXPECT_EQ(d.triangles.size() > 0, true);
    if (e.kind == LawsonEvent::kDuplicate) {
      EXPECT_EQ(points[e.edge[0]], points[e.point]);
    } else if (finite) {
      for (int i = 0; i < 3; ++i)
        EXPECT_GE(orient2d(points[t[i]], points[t[(i + 1) % 3]], points[e.point]), 0);
    }
  }
  EXPECT_EQ(placed, points.size() - 3);
  EXPECT_GT(flips, points.size());  // random insertion flips about 3 edges per point
}

TEST(PlanarDrawing, DrawsStepsAndSaysWhatItCannotDraw) {
  const std::string square = R"("points": [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.4]])";
  auto drawing = [&](const std::string& rest) {
    return nlohmann::json::parse(planar_drawing_json("{" + square + ", " + rest + "}"));
  };
  const auto finished =
      drawing(R"("segments": [[0, 2]], "step": -1, "box": [0, 0, 1, 1], "circles": true)");
  EXPECT_EQ(finished["triangles"].size(), 4u);
  EXPECT_EQ(finished["hull"].size(), 4u);
  ASSERT_EQ(finished["circles"].size(), 4u);
  const double corners[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.4}};
  for (size_t t = 0; t < 4; ++t) {  // each circle through its triangle's corners
    const auto& c = finished["circles"][t];
    for (const auto& i : finished["triangles"][t])
      EXPECT_NEAR(std::hypot(corners[i.get<int>()][0] - c["centre"][0].get<double>(),
                             corners[i.get<int>()][1] - c["centre"][1].get<double>()),
                  c["radius"].get<double>(), 1e-12);
  }
  EXPECT_EQ(finished["constraints"], nlohmann::json::parse("[[0, 2]]"));
  EXPECT_EQ(finished["cells"].size(), 5u);
  EXPECT_EQ(finished["step"], finished["steps"]);
  EXPECT_FALSE(finished.contains("event"));

  const auto first = drawing(R"("segments": [], "step": 0, "box": [0, 0, 1, 1], "circles": true)");
  EXPECT_EQ(first["triangles"].size(), 1u);
  EXPECT_EQ(first["event"]["point"], 3);
  EXPECT_EQ(first["inserted"], 3);
  EXPECT_EQ(first["event"]["kind"], "insert");
  EXPECT_EQ(first["event"]["triangle"].dump().find("-1") != std::string::npos, true);
  EXPECT_FALSE(first.contains("circle"));  // point 3 lands outside the hull, in a ghost
  // (0, 1) is on the circle of the first triangle: no flip. (0.5, 0.4) lands in it, and the
  // circle of its triangle with the diagonal holds (0, 1), so the diagonal flips.
  const auto inner = drawing(R"("segments": [], "step": 1, "box": [0, 0, 1, 1], "circles": true)");
  EXPECT_EQ(inner["event"]["kind"], "insert");
  EXPECT_EQ(inner["event"]["point"], 4);
  EXPECT_EQ(inner["triangles"].size(), 2u);
  const auto flip = drawing(R"("segments": [], "step": 2, "box": [0, 0, 1, 1], "circles": true)");
  EXPECT_EQ(flip["event"]["kind"], "flip");
  EXPECT_EQ(flip["event"]["point"], 3);
  EXPECT_EQ(flip["triangles"].size(), 4u);
  EXPECT_EQ(flip["cells"].size(), 0u);  // mid-flips the dual is no Voronoi diagram
  EXPECT_NEAR(inner["circle"]["radius"].get<double>(), std::sqrt(0.5), 1e-15);

  const auto crossing =
      drawing(R"("segments": [[0, 2], [1, 3]], "step": -1, "box": [0, 0, 1, 1], "circles": true)");
  EXPECT_NE(crossing["note"].get<std::string>().find("cross"), std::string::npos);
  EXPECT_EQ(crossing["triangles"].size(), 4u);

  const auto two = nlohmann::json::parse(planar_drawing_json(
      R"({"points": [[0, 0], [1, 0]], "segments": [], "step": -1, "box": [0, 0, 1, 1], "circles": false})"));
  EXPECT_NE(two["note"].get<std::string>().find("3"), std::string::npos);
  EXPECT_NE(error_of([] { planar_drawing_json(R"({"points": 3})"); }).find("planar request"),
            std::string::npos);
}
