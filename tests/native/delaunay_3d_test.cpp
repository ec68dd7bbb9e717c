// 3D Delaunay: every tetrahedron is positive and passes the exact empty-sphere test against
// every point, the tetrahedra fill the hull (volume, Euler's formula), degenerate inputs
// (lattices, duplicates, 1e9 offsets) give valid results or clear refusals; alpha shapes of
// sphere samples, clean and scanned, are closed manifold spheres through every point.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/delaunay/alpha_shape.h"
#include "core/delaunay/delaunay_3d.h"
#include "core/geometry/predicates.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "test_util.h"

using namespace polylab;

namespace {

// Positive tetrahedra, neighbours that agree, no point strictly inside any circumsphere (all
// points checked up to `exhaustive` points), V - E + F - T = 1, and the volume.
double expect_delaunay(const std::vector<Vec3>& p, const Delaunay3d& d, size_t exhaustive = 1500) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::set<std::array<uint32_t, 3>> faces;
  std::set<uint32_t> used;
  double volume = 0;
  for (size_t t = 0; t < d.tetrahedra.size(); ++t) {
    const auto& v = d.tetrahedra[t];
    EXPECT_EQ(orient3d(p[v[0]], p[v[1]], p[v[2]], p[v[3]]), 1);
    volume += (p[v[1]] - p[v[0]]).dot((p[v[2]] - p[v[0]]).cross(p[v[3]] - p[v[0]])) / -6;
    for (int i = 0; i < 4; ++i) {
      used.insert(v[i]);
      for (int j = i + 1; j < 4; ++j) edges.insert(std::minmax(v[i], v[j]));
      std::array<uint32_t, 3> f = {v[(i + 1) % 4], v[(i + 2) % 4], v[(i + 3) % 4]};
      std::sort(f.begin(), f.end());
      faces.insert(f);
      const uint32_t n = d.neighbours[t][i];
      if (n == Delaunay3d::kHull) continue;
      // The neighbour holds the face and points back.
      size_t shared = 0, back = 0;
      for (int k = 0; k < 4; ++k) {
        shared += std::find(v.begin(), v.end(), d.tetrahedra[n][k]) != v.end();
        back += d.neighbours[n][k] == t;
      }
      EXPECT_EQ(shared, 3u);
      EXPECT_EQ(back, 1u);
    }
  }
  EXPECT_EQ(int64_t(used.size()) - int64_t(edges.size()) + int64_t(faces.size()) -
                int64_t(d.tetrahedra.size()),
            1);
  if (p.size() <= exhaustive) {
    for (const auto& v : d.tetrahedra)
      for (const Vec3& q : p) EXPECT_LE(insphere(p[v[0]], p[v[1]], p[v[2]], p[v[3]], q), 0);
  }
  return volume;
}

}  // namespace

TEST(Delaunay3d, RandomPointsFarFromTheOriginWithDuplicates) {
  Random random(41);
  std::vector<Vec3> points;
  const Vec3 offset(1e9, -1e9, 1e9);
  for (int i = 0; i < 1200; ++i)
    points.push_back(offset + Vec3(random.uniform(), random.uniform(), random.uniform()));
  for (int i = 0; i < 100; ++i) points.push_back(points[size_t(random.below(1200))]);
  // And points a last bit apart.
  points.push_back(offset + Vec3(0.5, 0.5, 0.5));
  points.push_back(offset + Vec3(std::nextafter(0.5, 1.0), 0.5, 0.5));
  const Delaunay3d d = delaunay_3d(points, quiet);
  EXPECT_GE(d.duplicates, 90u);
  expect_delaunay(points, d);
}

TEST(Delaunay3d, ACubicLatticeIsCosphericalEverywhere) {
  // 7^3 lattice points: every cube's eight corners share a sphere, so every choice is a tie.
  std::vector<Vec3> points;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 7; ++k) points.emplace_back(i, j, k);
  const Delaunay3d d = delaunay_3d(points, quiet);
  EXPECT_NEAR(expect_delaunay(points, d), 216.0, 1e-9);
  // Points on a sphere, all cospherical, with the centre.
  std::vector<Vec3> ball = {{0, 0, 0}};
  for (int i = -1; i <= 1; i += 2)
    for (int k = 0; k < 3; ++k) {
      Vec3 q = Vec3::Zero();
      q[k] = i;
      ball.push_back(q);
    }
  expect_delaunay(ball, delaunay_3d(ball, quiet));
}

TEST(Delaunay3d, RefusesWhatHasNoTetrahedra) {
  auto error = [](const std::vector<Vec3>& p) { return error_of([&] { delaunay_3d(p, quiet); }); };
  EXPECT_NE(error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("at least 4"), std::string::npos);
  EXPECT_NE(error({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}).find("one place"),
            std::string::npos);
  EXPECT_NE(error({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {0, 0, 0}}).find("line"),
            std::string::npos);
  EXPECT_NE(error({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}, {0.5, 0.2, 1}}).find("plane"),
            std::string::npos);
  EXPECT_NE(error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}}).find("not a number"),
            std::string::npos);
}

namespace {

// Points on the unit sphere, uniform, and the same scanned: noisy along the normal, denser on
// one side.
std::vector<Vec3> sphere_points(size_t n, double noise, uint64_t seed) {
  Random random(seed);
  std::vector<Vec3> points;
  while (points.size() < n) {
    const Vec3 d = Vec3(random.normal(), random.normal(), random.normal()).normalized();
    if (noise > 0 && d.x() < 0 && random.uniform() < 0.5) continue;  // uneven density
    points.push_back(d * (1 + noise * random.normal()));
  }
  return points;
}

void expect_closed_sphere(const HalfedgeMesh& mesh, size_t points) {
  EXPECT_MESH_VALID(mesh);
  EXPECT_TRUE(boundary_loops(mesh).empty());
  EXPECT_EQ(genus(mesh), 0);
  EXPECT_EQ(connected_components(mesh).count, 1u);
  EXPECT_EQ(mesh.n_vertices(), points);
  EXPECT_GT(enclosed_volume(mesh), 0);  // facing out
}

}  // namespace

TEST(AlphaShape, DenseSphereSamplesGiveAClosedManifoldSphere) {
  const std::vector<Vec3> points = sphere_points(4000, 0, 5);
  PolygonSoup soup;
  soup.positions = points;
  Model model{build_mesh(soup).mesh, {}};
  // alpha of 0.1 diagonals is about 0.35 radii: the spacing is below 0.1 radii.
  const OpResult r = run_op(model, "recon.alpha_shape", {{"alpha_ratio", "0.1"}});
  expect_closed_sphere(model.mesh, points.size());
  EXPECT_TRUE(r.figures.at("manifold").get<bool>());
  // A ball far smaller than the spacing touches nothing: a clear message, the model kept.
  Model kept{build_mesh(soup).mesh, {}};
  EXPECT_NE(error_of([&] {
              run_op(kept, "recon.alpha_shape", {{"alpha_ratio", "0.0002"}});
            }).find("spacing"),
            std::string::npos);
  EXPECT_EQ(kept.mesh.n_vertices(), points.size());
}

TEST(AlphaShape, AScannedSphereAndASolidBall) {
  // A scan: noise of 0.2% of the radius, half the density on one side.
  const std::vector<Vec3> scan = sphere_points(5000, 0.002, 6);
  const AlphaShape shape = alpha_shape(scan, 0.3, quiet);
  PolygonSoup soup;
  soup.positions = scan;
  for (const auto& t : shape.triangles) soup.add_face({t[0], t[1], t[2]});
  const BuildResult built = build_mesh(soup, {NonManifoldPolicy::Split});
  EXPECT_TRUE(built.report.manifold());
  expect_closed_sphere(built.mesh, scan.size());
  // Points filling a ball: the surface bounds the solid, its volume near the ball's.
  Random random(7);
  std::vector<Vec3> ball;
  while (ball.size() < 6000) {
    const Vec3 q(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    if (q.norm() < 1) ball.push_back(q);
  }
  const AlphaShape solid = alpha_shape(ball, 0.5, quiet);
  EXPECT_GT(solid.solid_tetrahedra, solid.tetrahedra / 2);
  PolygonSoup filled;
  filled.positions = ball;
  for (const auto& t : solid.triangles) filled.add_face({t[0], t[1], t[2]});
  const BuildResult ball_built = build_mesh(filled, {NonManifoldPolicy::Split});
  EXPECT_TRUE(ball_built.report.manifold());
  EXPECT_TRUE(boundary_loops(ball_built.mesh).empty());
  EXPECT_EQ(genus(ball_built.mesh), 0);
  // The points' hull loses some of the ball (about n^(-2/3)); the ball carves a little more.
  EXPECT_GT(enclosed_volume(ball_built.mesh), 0.9 * 4 * M_PI / 3);
  EXPECT_LT(enclosed_volume(ball_built.mesh), 4 * M_PI / 3);
}
