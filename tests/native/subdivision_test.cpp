// Subdivision schemes and limit surfaces: element counts per level, topology kept, the limit
// masks against the closed forms of the box spline and the bicubic B-spline, convergence of
// the levels to the limit at the rate of the subdivision matrix's eigenvalues, straight
// creases, fixed boundaries, attributes carried along, and clear refusals.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <set>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/mesh/triangulate.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "core/subdivision/butterfly.h"
#include "core/subdivision/catmull_clark.h"
#include "core/subdivision/doo_sabin.h"
#include "core/subdivision/limit.h"
#include "core/subdivision/loop.h"
#include "core/subdivision/midpoint.h"
#include "core/subdivision/sqrt3.h"
#include "test_util.h"

using namespace polylab;

namespace {

SubdivisionParams levels(int n, double crease_angle = 0,
                         SubdivisionBoundary boundary = SubdivisionBoundary::Smooth) {
  SubdivisionParams p;
  p.levels = n;
  p.crease_angle = crease_angle;
  p.boundary = boundary;
  return p;
}

// A torus grid of (n x m) quads whose vertex (i, j) has index j * n + i, optionally split into
// triangles along one diagonal: every vertex regular (valence 4, or 6 for triangles).
HalfedgeMesh torus_lattice(int n, int m, bool triangles) {
  std::vector<Vec3> positions;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      // An uneven torus, so no mask is helped by symmetry.
      positions.emplace_back((2 + 0.7 * std::cos(v)) * std::cos(u),
                             (2.3 + 0.5 * std::cos(v)) * std::sin(u), 0.6 * std::sin(v) + 0.1 * u);
    }
  auto id = [&](int i, int j) { return uint32_t(((j + m) % m) * n + (i + n) % n); };
  std::vector<std::vector<uint32_t>> faces;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      if (triangles) {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return mesh_from_polygons(positions, faces);
}

// The uniform cubic B-spline basis function, centred at 0 with support [-2, 2].
double cubic_bspline(double t) {
  t = std::abs(t);
  if (t >= 2) return 0;
  if (t >= 1) return std::pow(2 - t, 3) / 6;
  return (4 - 6 * t * t + 3 * t * t * t) / 6;
}

double max_coordinate(const Vec3& p) {
  return p.cwiseAbs().maxCoeff();
}

// Planar discs side by side, one per valence k in [lo, hi]: a centre of valence k (vertex 0 of
// its disc), a regular ring of k vertices around it, and an outer boundary ring of 2k.
HalfedgeMesh valence_discs(uint32_t lo, uint32_t hi) {
  std::vector<Vec3> positions;
  std::vector<std::vector<uint32_t>> faces;
  for (uint32_t k = lo; k <= hi; ++k) {
    const uint32_t c = uint32_t(positions.size());
    const Vec3 offset(5.0 * k, 0, 0);
    positions.push_back(offset);
    for (uint32_t i = 0; i < k; ++i) {
      const double t = 2 * M_PI * i / k;
      positions.push_back(offset + Vec3(std::cos(t), std::sin(t), 0));
    }
    for (uint32_t j = 0; j < 2 * k; ++j) {
      const double t = M_PI * j / k;
      positions.push_back(offset + 2 * Vec3(std::cos(t), std::sin(t), 0));
    }
    auto r1 = [&](uint32_t i) { return c + 1 + i % k; };
    auto r2 = [&](uint32_t j) { return c + 1 + k + j % (2 * k); };
    for (uint32_t i = 0; i < k; ++i) {
      faces.push_back({c, r1(i), r1(i + 1)});
      faces.push_back({r1(i), r2(2 * i), r2(2 * i + 1)});
      faces.push_back({r1(i), r2(2 * i + 1), r1(i + 1)});
      faces.push_back({r1(i + 1), r2(2 * i + 1), r2(2 * i + 2)});
    }
  }
  return mesh_from_polygons(positions, faces);
}

}  // namespace

TEST(Subdivision, ElementCountsPerLevel) {
  const HalfedgeMesh ico = make_icosphere(1.0, 1);  // 42 vertices, 120 edges, 80 faces
  ASSERT_EQ(ico.n_faces(), 80u);
  for (int n = 1; n <= 3; ++n) {
    const HalfedgeMesh loop = subdivide_loop(ico, levels(n), quiet);
    EXPECT_EQ(loop.n_faces(), 80u * size_t(std::pow(4, n))) << "Loop x4 per level";
    const HalfedgeMesh mid = subdivide_midpoint(ico, levels(n), quiet);
    EXPECT_EQ(mid.n_faces(), loop.n_faces());
  }
  EXPECT_EQ(subdivide_loop(ico, levels(1), quiet).n_vertices(), 42u + 120u);  // V + E
  // Catmull-Clark: F polygons with D corners in all become D quads, then x4 per level.
  const HalfedgeMesh bunny = make_bunny();
  const HalfedgeMesh cc1 = subdivide_catmull_clark(bunny, levels(1), quiet);
  EXPECT_EQ(cc1.n_faces(), 3 * bunny.n_faces());
  EXPECT_TRUE(cc1.is_quad_mesh());
  EXPECT_EQ(cc1.n_vertices(), bunny.n_vertices() + bunny.n_edges() + bunny.n_faces());
  EXPECT_EQ(subdivide_catmull_clark(bunny, levels(2), quiet).n_faces(), 12 * bunny.n_faces());
  // A mesh of mixed polygons: a cube whose top is one pentagon-split (a quad and a triangle).
  const HalfedgeMesh mixed = mesh_from_polygons(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6}, {4, 6, 7}});
  EXPECT_EQ(subdivide_catmull_clark(mixed, levels(1), quiet).n_faces(), 5u * 4 + 2 * 3);
}

TEST(Subdivision, KeepsGenusManifoldnessAndBoundaries) {
  const HalfedgeMesh torus = make_torus(1.0, 0.4, 24, 12);
  const HalfedgeMesh torus_quads = make_torus(1.0, 0.4, 24, 12, true);
  const HalfedgeMesh cylinder = make_cylinder(1.0, 2.0, 16, 4);
  for (const HalfedgeMesh& m :
       {subdivide_loop(torus, levels(2), quiet), subdivide_midpoint(torus, levels(2), quiet),
        subdivide_catmull_clark(torus_quads, levels(2), quiet),
        subdivide_catmull_clark(torus, levels(1), quiet)}) {
    EXPECT_MESH_VALID(m);
    EXPECT_EQ(genus(m), 1);
    EXPECT_EQ(boundary_loops(m).size(), 0u);
  }
  for (const HalfedgeMesh& m : {subdivide_loop(cylinder, levels(2), quiet),
                                subdivide_catmull_clark(cylinder, levels(2), quiet)}) {
    EXPECT_MESH_VALID(m);
    EXPECT_EQ(boundary_loops(m).size(), 2u);
    EXPECT_EQ(genus(m), 0);
  }
}

TEST(SubdivisionLimit, LoopOnARegularPatchIsTheQuarticBoxSpline) {
  // At a lattice point the quartic box spline of Loop's regular scheme weighs the point 1/2 and
  // each of its six neighbours 1/12 (its values at the lattice, Loop 1987).
  const int n = 9, m = 7;
  const HalfedgeMesh lattice = torus_lattice(n, m, true);
  const LimitResult limit = limit_surface(lattice, LimitScheme::Loop);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const auto p = [&](int di, int dj) {
        return lattice.position(VertexId(uint32_t(((j + dj + m) % m) * n + (i + di + n) % n)));
      };
      const Vec3 box =
          0.5 * p(0, 0) + (p(1, 0) + p(-1, 0) + p(0, 1) + p(0, -1) + p(1, 1) + p(-1, -1)) / 12;
      EXPECT_LT((limit.positions[size_t(j * n + i)] - box).norm(), 1e-12);
    }
}

TEST(SubdivisionLimit, CatmullClarkOnARegularPatchIsTheBicubicBSpline) {
  const int n = 8, m = 6;
  const HalfedgeMesh lattice = torus_lattice(n, m, false);
  const LimitResult limit = limit_surface(lattice, LimitScheme::CatmullClark);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      // The tensor-product B-spline at the knot (i, j): sum of B(di) B(dj) p(i + di, j + dj).
      Vec3 surface = Vec3::Zero();
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          surface +=
              cubic_bspline(di) * cubic_bspline(dj) *
              lattice.position(VertexId(uint32_t(((j + dj + m) % m) * n + (i + di + n) % n)));
      EXPECT_LT((limit.positions[size_t(j * n + i)] - surface).norm(), 1e-12);
    }
}

TEST(SubdivisionLimit, LoopLevelsConvergeAtTheSubdominantEigenvalue) {
  // For a smooth vertex of valence n, the vertex and the mean of its ring refine by the 2x2
  // matrix [[1 - n beta, n beta], [3/8, 5/8]]: the distance to the limit shrinks by exactly
  // 5/8 - n beta per level (1/4 at valence 6).
  EXPECT_NEAR(loop_beta(3), 3.0 / 16, 1e-16);  // Loop's weights at valence 3 and 6
  EXPECT_NEAR(loop_beta(6), 1.0 / 16, 1e-16);
  const HalfedgeMesh bunny = make_bunny();
  const LimitResult limit = limit_surface(bunny, LimitScheme::Loop);
  std::vector<HalfedgeMesh> meshes{bunny};
  for (int k = 1; k <= 3; ++k) meshes.push_back(subdivide_loop(meshes.back(), levels(1), quiet));
  size_t checked = 0;
  for (VertexId v : bunny.vertices()) {
    const size_t n = bunny.valence(v);
    const double lambda = 5.0 / 8.0 - double(n) * loop_beta(n);
    for (int k = 0; k + 1 < int(meshes.size()); ++k) {
      // Old vertices keep their indices at every level.
      const Vec3 d0 = meshes[size_t(k)].position(v) - limit.positions[v.idx()];
      const Vec3 d1 = meshes[size_t(k + 1)].position(v) - limit.positions[v.idx()];
      EXPECT_LT((d1 - lambda * d0).norm(), 1e-12) << "vertex " << v.idx() << " level " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * bunny.n_vertices());
}

TEST(SubdivisionLimit, CatmullClarkLevelsConvergeAtTheSubdominantEigenvalue) {
  // Around a vertex of valence n in a quad mesh, the vertex, the mean of its edge neighbours
  // and the mean of its diagonal neighbours refine by a 3x3 matrix; the distance to the limit
  // shrinks by its largest eigenvalue below 1. An icosahedron and a coarse torus, refined once,
  // have vertices of valence 3, 4, 5 and 6.
  for (const HalfedgeMesh& coarse : {make_icosphere(1.0, 0), make_torus(1.0, 0.4, 6, 4)}) {
    const HalfedgeMesh start = subdivide_catmull_clark(coarse, levels(1), quiet);
    const LimitResult limit = limit_surface(start, LimitScheme::CatmullClark);
    std::vector<HalfedgeMesh> meshes{start};
    for (int k = 1; k <= 6; ++k)
      meshes.push_back(subdivide_catmull_clark(meshes.back(), levels(1), quiet));
    for (size_t n = 3; n <= 6; ++n) {
      const double nn = double(n);
      Eigen::Matrix3d s;
      s << (4 * nn - 7) / (4 * nn), 6 / (4 * nn), 1 / (4 * nn), 3.0 / 8, 1.0 / 2, 1.0 / 8, 1.0 / 4,
          1.0 / 2, 1.0 / 4;
      double lambda = 0;
      for (const auto& e : s.eigenvalues())
        if (std::abs(e.real() - 1) > 1e-9) lambda = std::max(lambda, std::abs(e.real()));
      double before = 0, after = 0;
      for (VertexId v : start.vertices()) {
        if (start.valence(v) != n) continue;
        before = std::max(before, (meshes[5].position(v) - limit.positions[v.idx()]).norm());
        after = std::max(after, (meshes[6].position(v) - limit.positions[v.idx()]).norm());
      }
      if (before == 0) continue;  // no vertex of this valence here
      EXPECT_NEAR(after / before, lambda, 0.01 * lambda) << "valence " << n;
    }
  }
}

TEST(SubdivisionLimit, NormalsAreTheSurfaceNormals) {
  // On a sphere-like mesh the limit normal at a vertex is close to the radial direction, and
  // on a flat grid it is the plane's normal exactly, boundary included.
  const LimitResult sphere = limit_surface(make_icosphere(1.0, 3), LimitScheme::Loop);
  for (size_t i = 0; i < sphere.positions.size(); ++i)
    EXPECT_GT(sphere.normals[i].dot(sphere.positions[i].normalized()), 0.999);
  for (const bool quads : {false, true}) {
    const HalfedgeMesh grid = make_grid(6, 5, 1.0, 1.0, quads);
    const LimitResult flat =
        limit_surface(grid, quads ? LimitScheme::CatmullClark : LimitScheme::Loop);
    for (VertexId v : grid.vertices()) {
      EXPECT_NEAR(flat.normals[v.idx()].z(), 1.0, 1e-12) << v.idx();
      EXPECT_NEAR(flat.positions[v.idx()].z(), 0.0, 1e-15);
    }
  }
}

TEST(SubdivisionLimit, BoundaryNormalsAreTheLimitSurfaces) {
  // An open mesh with boundary vertices of one to seven faces (a cut Catmull-Clark sphere,
  // wavy; triangulated and refined once for Loop): at each boundary vertex the mean normal of
  // its faces, level after level, must tend to the limit normal.
  const HalfedgeMesh round = subdivide_catmull_clark(make_icosphere(1.0, 0), levels(1), quiet);
  PolygonSoup soup;
  soup.positions = round.positions();
  for (Vec3& p : soup.positions) p.z() += 0.3 * std::sin(3 * p.x());
  for (FaceId f : round.faces()) {
    if (face_centroid(round, f).z() > 0.25) continue;
    for (VertexId v : round.vertices(f)) soup.face_vertices.push_back(v.idx());
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  }
  const HalfedgeMesh cut = build_mesh(soup).mesh;
  for (const bool quads : {true, false}) {
    HalfedgeMesh coarse = cut;
    if (!quads) {
      triangulate(coarse, quiet);
      coarse = subdivide_loop(coarse, levels(1), quiet);
    }
    const LimitResult limit =
        limit_surface(coarse, quads ? LimitScheme::CatmullClark : LimitScheme::Loop);
    std::vector<HalfedgeMesh> meshes{coarse};
    for (int level = 1; level <= (quads ? 7 : 6); ++level)
      meshes.push_back(quads ? subdivide_catmull_clark(meshes.back(), levels(1), quiet)
                             : subdivide_loop(meshes.back(), levels(1), quiet));
    auto angle_at = [&](const HalfedgeMesh& fine, VertexId v) {
      Vec3 mean = Vec3::Zero();
      for (FaceId f : fine.faces(v)) mean += face_normal(fine, f) * face_area(fine, f);
      return std::acos(std::clamp(mean.normalized().dot(limit.normals[v.idx()]), -1.0, 1.0)) * 180 /
             M_PI;
    };
    std::set<size_t> seen;
    for (VertexId v : coarse.vertices()) {
      if (coarse.is_isolated(v) || !coarse.is_boundary(v)) continue;
      const size_t faces = coarse.faces(v).size();
      // Hoppe's rules leave a Loop boundary vertex of two faces a kink: its faces' normals stay
      // the same level after level, so there is no tangent plane to compare with.
      if (!quads && faces == 2) continue;
      seen.insert(faces);
      const double early = angle_at(meshes[3], v), late = angle_at(meshes.back(), v);
      EXPECT_LT(late, 1.0) << faces << " faces";
      EXPECT_TRUE(late < 0.01 || late < 0.85 * early)
          << faces << " faces: " << early << " " << late;
      // And the vertex itself tends to its limit position.
      const double far = (meshes[3].position(v) - limit.positions[v.idx()]).norm();
      const double near = (meshes.back().position(v) - limit.positions[v.idx()]).norm();
      EXPECT_TRUE(near < 1e-12 || near < 0.2 * far) << faces << " faces: " << far << " " << near;
    }
    EXPECT_GE(seen.size(), 3u);  // boundary vertices of several valences
  }
}

TEST(Subdivision, CreasesOfACubeStayStraight) {
  // With its edges as creases, a cube stays a cube under every scheme with creases: every
  // vertex on its surface, the corners where they were. Without creases it rounds.
  const HalfedgeMesh quads = make_cube(2.0, 2, true);
  const HalfedgeMesh triangles = make_cube(2.0, 2, false);
  for (const HalfedgeMesh& m : {subdivide_catmull_clark(quads, levels(3, 30), quiet),
                                subdivide_loop(triangles, levels(3, 30), quiet),
                                subdivide_doo_sabin(quads, levels(3, 30), quiet)}) {
    EXPECT_MESH_VALID(m);
    size_t corners = 0;
    for (VertexId v : m.vertices()) {
      EXPECT_NEAR(max_coordinate(m.position(v)), 1.0, 1e-12);
      corners += (m.position(v).cwiseAbs() - Vec3::Ones()).norm() < 1e-15;
    }
    EXPECT_EQ(corners, 8u);
  }
  const HalfedgeMesh round = subdivide_catmull_clark(quads, levels(3), quiet);
  double lowest = 1;
  for (VertexId v : round.vertices()) lowest = std::min(lowest, max_coordinate(round.position(v)));
  EXPECT_LT(lowest, 0.9);
}

TEST(Subdivision, FixedBoundariesStayAndSmoothOnesFollowTheBSpline) {
  // A bent open grid: with a fixed boundary the boundary vertices do not move; with a smooth
  // one the boundary is a cubic B-spline of the boundary polygon, so a straight boundary side
  // stays on its line.
  HalfedgeMesh grid = make_grid(6, 6, 1.0, 1.0, false);
  for (VertexId v : grid.vertices()) {
    Vec3& p = grid.position(v);
    p.z() = 0.3 * std::sin(3 * p.x()) * std::cos(2 * p.y());
  }
  const HalfedgeMesh fixed = subdivide_loop(grid, levels(2, 0, SubdivisionBoundary::Fixed), quiet);
  for (VertexId v : grid.vertices())
    if (grid.is_boundary(v)) {
      EXPECT_EQ(fixed.position(v), grid.position(v));
    }
  // On a tube each boundary vertex refines by the cubic B-spline's vertex rule (a + 6 v + b) / 8,
  // and its limit is (a + 4 v + b) / 6.
  for (const bool quads : {false, true}) {
    HalfedgeMesh tube = make_cylinder(1.0, 1.0, 12, 3, quads);
    for (VertexId v : tube.vertices()) tube.position(v).x() *= 1 + 0.3 * tube.position(v).z();
    const HalfedgeMesh fine = quads ? subdivide_catmull_clark(tube, levels(1), quiet)
                                    : subdivide_loop(tube, levels(1), quiet);
    const LimitResult limit =
        limit_surface(tube, quads ? LimitScheme::CatmullClark : LimitScheme::Loop);
    size_t checked = 0;
    for (VertexId v : tube.vertices()) {
      if (!tube.is_boundary(v)) continue;
      Vec3 ends = Vec3::Zero();
      for (VertexId w : tube.vertices(v))
        if (tube.is_boundary(tube.find_edge(v, w))) ends += tube.position(w);
      EXPECT_LT((fine.position(v) - (ends + 6 * tube.position(v)) / 8).norm(), 1e-14);
      EXPECT_LT((limit.positions[v.idx()] - (ends + 4 * tube.position(v)) / 6).norm(), 1e-14);
      ++checked;
    }
    EXPECT_EQ(checked, 24u);
  }
  HalfedgeMesh flat = make_grid(6, 6, 1.0, 1.0, true);
  const HalfedgeMesh smooth = subdivide_catmull_clark(flat, levels(2), quiet);
  for (VertexId v : smooth.vertices())
    if (smooth.is_boundary(v)) {
      const Vec3& p = smooth.position(v);
      const double to_side = std::min({p.x(), 1 - p.x(), p.y(), 1 - p.y()});
      EXPECT_NEAR(to_side, 0.0, 1e-15);
    }
}

TEST(Subdivision, CarriesTextureCoordinatesAlong) {
  // Corner UVs equal to the positions: midpoint subdivision keeps them equal everywhere, and
  // the other schemes give every corner of the refined mesh a UV inside the square.
  HalfedgeMesh grid = make_grid(4, 3, 1.0, 1.0, false);
  auto uv = grid.add_halfedge_property<Vec2>("h:texcoord");
  for (HalfedgeId h : grid.halfedges())
    if (!grid.is_boundary(h)) uv[h] = grid.position(grid.to_vertex(h)).head<2>();
  const HalfedgeMesh mid = subdivide_midpoint(grid, levels(2), quiet);
  const auto muv = mid.get_halfedge_property<Vec2>("h:texcoord");
  ASSERT_TRUE(muv);
  for (HalfedgeId h : mid.halfedges())
    if (!mid.is_boundary(h)) {
      EXPECT_LT((muv[h] - mid.position(mid.to_vertex(h)).head<2>()).norm(), 1e-15);
    }
  for (const HalfedgeMesh& m :
       {subdivide_loop(grid, levels(2), quiet), subdivide_catmull_clark(grid, levels(1), quiet)}) {
    const auto t = m.get_halfedge_property<Vec2>("h:texcoord");
    ASSERT_TRUE(t);
    for (HalfedgeId h : m.halfedges())
      if (!m.is_boundary(h)) {
        EXPECT_TRUE((t[h].array() >= 0).all() && (t[h].array() <= 1).all());
      }
  }
}

TEST(Subdivision, RefusesWhatItCannotSubdivide) {
  const HalfedgeMesh quads = make_cube(2.0, 2, true);
  EXPECT_NE(error_of([&] { subdivide_loop(quads, levels(1), quiet); }).find("mesh.triangulate"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              limit_surface(make_bunny(), LimitScheme::CatmullClark);
            }).find("subdivide.catmull_clark"),
            std::string::npos);
  // Through the registry: too many levels are refused before any work, the model unchanged.
  Model model{make_bunny(), {}};
  const Operation& loop = registry().get("subdivide.loop");
  EXPECT_NE(error_of([&] {
              run_operation(
                  model, loop,
                  loop.parse(std::vector<std::pair<std::string, std::string>>{{"levels", "8"}}),
                  quiet);
            }).find("use fewer levels"),
            std::string::npos);
  EXPECT_EQ(model.mesh.n_faces(), 3674u);
}

TEST(Butterfly, KeepsEveryVertexExactly) {
  HalfedgeMesh open = make_cylinder(1.0, 1.0, 12, 4);
  for (const HalfedgeMesh& coarse : {make_bunny(), open}) {
    const HalfedgeMesh fine = subdivide_butterfly(coarse, levels(2), quiet);
    EXPECT_MESH_VALID(fine);
    EXPECT_EQ(fine.n_faces(), 16 * coarse.n_faces());
    for (VertexId v : coarse.vertices()) EXPECT_EQ(fine.position(v), coarse.position(v));
  }
}

TEST(Butterfly, ReproducesCubicsOnARegularGrid) {
  // Away from the boundary a triangulated grid is the regular lattice (affinely), where the
  // 8-point butterfly reproduces cubic polynomials: every edge point lies on the cubic.
  const int n = 10;
  HalfedgeMesh grid = make_grid(n, n, 1.0, 1.0, false);
  auto cubic = [](double x, double y) {
    return 0.3 * x * x * x - 0.7 * x * x * y + 0.2 * y * y * y + 0.5 * x * y - 0.1 * x + 0.4;
  };
  for (VertexId v : grid.vertices()) {
    Vec3& p = grid.position(v);
    p.z() = cubic(p.x(), p.y());
  }
  const HalfedgeMesh fine = subdivide_butterfly(grid, levels(1), quiet);
  size_t checked = 0;
  for (EdgeId e : grid.edges()) {
    const Vec3 a = grid.position(grid.vertex(e, 0)), b = grid.position(grid.vertex(e, 1));
    // The stencil reaches two cells from the edge: keep to edges well inside.
    const double lo = 2.0 / n - 1e-9, hi = 1 - 2.0 / n + 1e-9;
    if (std::min({a.x(), a.y(), b.x(), b.y()}) < lo || std::max({a.x(), a.y(), b.x(), b.y()}) > hi)
      continue;
    const Vec3& q = fine.position(VertexId(uint32_t(grid.n_vertices() + e.idx())));
    EXPECT_NEAR(q.z(), cubic(q.x(), q.y()), 1e-13);
    EXPECT_LT((q.head<2>() - (a + b).head<2>() / 2).norm(), 1e-15);
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST(Butterfly, ReproducesPlanesAroundExtraordinaryVertices) {
  // Planar discs with interior vertices of valence 3 to 8 and a boundary: every stencil
  // (regular, extraordinary, boundary, mirrored wings) keeps the refined points in the plane.
  HalfedgeMesh discs = valence_discs(3, 8);
  auto plane = [](const Vec3& p) { return 0.3 * p.x() - 0.2 * p.y() + 1; };
  for (VertexId v : discs.vertices()) discs.position(v).z() = plane(discs.position(v));
  for (const HalfedgeMesh& fine :
       {subdivide_butterfly(discs, levels(3), quiet),
        subdivide_butterfly(discs, levels(2, 0, SubdivisionBoundary::Fixed), quiet)})
    for (VertexId v : fine.vertices())
      EXPECT_NEAR(fine.position(v).z(), plane(fine.position(v)), 1e-12);
}

TEST(Butterfly, ExtraordinaryStencilsAreZorinsWeights) {
  // One ring vertex raised by 1: the edge point from the centre towards ring vertex 0 rises by
  // that vertex's weight s_m (Zorin et al. 1996): k = 3: 5/12, -1/12, -1/12; k = 4: 3/8, 0,
  // -1/8, 0; k >= 5: (1/4 + cos(2 pi m / k) + cos(4 pi m / k) / 2) / k.
  for (uint32_t k : {3u, 4u, 5u, 7u}) {
    for (uint32_t raised = 0; raised < k; ++raised) {
      HalfedgeMesh disc = valence_discs(k, k);
      disc.position(VertexId(1 + raised)).z() = 1;
      const HalfedgeMesh fine = subdivide_butterfly(disc, levels(1), quiet);
      const EdgeId e = disc.find_edge(VertexId(0), VertexId(1));
      const double got = fine.position(VertexId(uint32_t(disc.n_vertices() + e.idx()))).z();
      const double t = 2 * M_PI * raised / k;
      const double want = k == 3   ? (raised == 0 ? 5.0 / 12 : -1.0 / 12)
                          : k == 4 ? (raised == 0   ? 3.0 / 8
                                      : raised == 2 ? -1.0 / 8
                                                    : 0.0)
                                   : (0.25 + std::cos(t) + 0.5 * std::cos(2 * t)) / k;
      EXPECT_NEAR(got, want, 1e-15) << "k " << k << " vertex " << raised;
    }
  }
}

TEST(Sqrt3, TriplesTheFacesAndKeepsTheTopology) {
  const HalfedgeMesh torus = make_torus(1.0, 0.4, 24, 12);
  for (int n = 1; n <= 3; ++n) {
    const HalfedgeMesh fine = subdivide_sqrt3(torus, levels(n), quiet);
    EXPECT_EQ(fine.n_faces(), torus.n_faces() * size_t(std::pow(3, n)));
    EXPECT_MESH_VALID(fine);
    EXPECT_EQ(genus(fine), 1);
  }
  // One level: old vertices keep their valence, every centroid has valence 6 (three corners
  // and three neighbouring centroids, after the flips).
  const HalfedgeMesh one = subdivide_sqrt3(torus, levels(1), quiet);
  for (VertexId v : one.vertices())
    EXPECT_EQ(one.valence(v), v.idx() < torus.n_vertices() ? torus.valence(v) : 6u) << v.idx();
}

TEST(Sqrt3, RelaxesRegularVerticesByKobbeltsWeights) {
  // Valence 6: alpha = (4 - 2 cos 60) / 9 = 1/3, so v' = 2/3 v + 1/18 of the ring's sum.
  const HalfedgeMesh lattice = torus_lattice(9, 7, true);
  const HalfedgeMesh fine = subdivide_sqrt3(lattice, levels(1), quiet);
  for (VertexId v : lattice.vertices()) {
    Vec3 ring = Vec3::Zero();
    for (VertexId w : lattice.vertices(v)) ring += lattice.position(w);
    EXPECT_LT((fine.position(v) - (2.0 / 3 * lattice.position(v) + ring / 18)).norm(), 1e-14);
  }
}

TEST(Sqrt3, RefinesBoundariesEverySecondLevelAsTernaryBSplines) {
  // A tube: after one level its boundary is unchanged; after two, each boundary edge is in
  // three and the old boundary vertices moved by the ternary mask (4 19 4) / 27.
  HalfedgeMesh tube = make_cylinder(1.0, 1.0, 12, 3);
  for (VertexId v : tube.vertices()) tube.position(v).x() *= 1 + 0.3 * tube.position(v).z();
  const HalfedgeMesh one = subdivide_sqrt3(tube, levels(1), quiet);
  EXPECT_MESH_VALID(one);
  size_t boundary_before = 0, boundary_one = 0, boundary_two = 0;
  for (EdgeId e : tube.edges()) boundary_before += tube.is_boundary(e);
  for (EdgeId e : one.edges()) boundary_one += one.is_boundary(e);
  EXPECT_EQ(boundary_one, boundary_before);
  for (VertexId v : tube.vertices())
    if (tube.is_boundary(v)) {
      EXPECT_EQ(one.position(v), tube.position(v));
    }
  const HalfedgeMesh two = subdivide_sqrt3(tube, levels(2), quiet);
  EXPECT_MESH_VALID(two);
  EXPECT_EQ(boundary_loops(two).size(), 2u);
  for (EdgeId e : two.edges()) boundary_two += two.is_boundary(e);
  EXPECT_EQ(boundary_two, 3 * boundary_before);
  for (VertexId v : tube.vertices()) {
    if (!tube.is_boundary(v)) continue;
    Vec3 ends = Vec3::Zero();
    for (VertexId w : tube.vertices(v))
      if (tube.is_boundary(tube.find_edge(v, w))) ends += tube.position(w);
    EXPECT_LT((two.position(v) - (19 * tube.position(v) + 4 * ends) / 27).norm(), 1e-14);
  }
}

TEST(DooSabin, MakesAFacePerFaceEdgeAndVertex) {
  const HalfedgeMesh bunny = make_bunny();
  const HalfedgeMesh one = subdivide_doo_sabin(bunny, levels(1), quiet);
  EXPECT_MESH_VALID(one);
  EXPECT_EQ(one.n_faces(), bunny.n_faces() + bunny.n_edges() + bunny.n_vertices());
  EXPECT_EQ(one.n_vertices(), 3 * bunny.n_faces());  // one per corner
  EXPECT_EQ(genus(subdivide_doo_sabin(make_torus(1.0, 0.4, 16, 8), levels(2), quiet)), 1);
  HalfedgeMesh tube = make_cylinder(1.0, 1.0, 12, 3, true);
  for (const auto boundary : {SubdivisionBoundary::Smooth, SubdivisionBoundary::Fixed}) {
    const HalfedgeMesh open = subdivide_doo_sabin(tube, levels(2, 0, boundary), quiet);
    EXPECT_MESH_VALID(open);
    EXPECT_EQ(boundary_loops(open).size(), 2u);
  }
}

TEST(DooSabin, OnQuadsItIsTheBiquadraticBSpline) {
  // In a quad the corner point is (9 v + 3 (its two neighbours) + the opposite corner) / 16,
  // the tensor product of Chaikin's 3/4 and 1/4.
  const HalfedgeMesh lattice = torus_lattice(8, 6, false);
  const HalfedgeMesh fine = subdivide_doo_sabin(lattice, levels(1), quiet);
  uint32_t next = 0;
  for (FaceId f : lattice.faces()) {
    std::vector<Vec3> p;
    for (VertexId v : lattice.vertices(f)) p.push_back(lattice.position(v));
    // The corner points follow the face's halfedges: the first is at the head of halfedge(f).
    for (int i = 0; i < 4; ++i) {
      const Vec3 want = (9 * p[size_t(i)] + 3 * (p[size_t((i + 1) % 4)] + p[size_t((i + 3) % 4)]) +
                         p[size_t((i + 2) % 4)]) /
                        16;
      EXPECT_LT((fine.position(VertexId(next++)) - want).norm(), 1e-14);
    }
  }
}

TEST(DooSabin, CreasesOnARealMeshKeepItsTopology) {
  // The bunny at a crease angle of 40 degrees: creases, darts where they end, corners where
  // they meet, and the open bottom. Every level stays a valid manifold of the same topology,
  // and the corners stay where they were.
  const HalfedgeMesh bunny = make_bunny();
  const std::vector<uint8_t> sharp = sharp_edges(bunny, 40);
  const auto classes = classify_vertices(bunny, sharp, SubdivisionBoundary::Smooth);
  size_t darts = 0, creases = 0, corners = 0;
  for (const VertexClass& c : classes) {
    darts += c.rule == VertexRule::Dart;
    creases += c.rule == VertexRule::Crease;
    corners += c.rule == VertexRule::Corner;
  }
  ASSERT_GT(darts * creases * corners, 0u);
  const HalfedgeMesh fine = subdivide_doo_sabin(bunny, levels(2, 40), quiet);
  EXPECT_MESH_VALID(fine);
  EXPECT_EQ(genus(fine), genus(bunny));
  EXPECT_EQ(boundary_loops(fine).size(), boundary_loops(bunny).size());
  size_t kept = 0;
  for (VertexId v : bunny.vertices()) {
    if (classes[v.idx()].rule != VertexRule::Corner) continue;
    for (VertexId w : fine.vertices()) kept += fine.position(w) == bunny.position(v);
  }
  EXPECT_EQ(kept, corners);
}

TEST(Subdivision, LoopCreaseEdgesNextToCurveEndsTakeHoppesMask) {
  // On a triangulated 4 x 4 sheet the boundary vertices with three faces are regular crease
  // vertices; (4, 0) has one face (a corner) and (0, 0) two (a non-regular crease). The edge
  // points between a regular one and such an end weigh them 5/8 and 3/8 (Hoppe et al. 1994);
  // between two regular ones it is the midpoint.
  const HalfedgeMesh grid = make_grid(4, 4, 1.0, 1.0, false);
  const HalfedgeMesh fine = subdivide_loop(grid, levels(1), quiet);
  auto at = [&](int i, int j) { return VertexId(uint32_t(j * 5 + i)); };
  auto edge_point = [&](VertexId a, VertexId b) {
    return fine.position(VertexId(uint32_t(grid.n_vertices() + grid.find_edge(a, b).idx())));
  };
  EXPECT_EQ(grid.faces(at(4, 0)).size(), 1u);
  EXPECT_EQ(grid.faces(at(0, 0)).size(), 2u);
  EXPECT_EQ(grid.faces(at(3, 0)).size(), 3u);
  EXPECT_NEAR(edge_point(at(3, 0), at(4, 0)).x(), 5.0 / 8 * 0.75 + 3.0 / 8 * 1.0, 1e-15);
  EXPECT_NEAR(edge_point(at(0, 0), at(1, 0)).x(), 5.0 / 8 * 0.25, 1e-15);
  EXPECT_NEAR(edge_point(at(1, 0), at(2, 0)).x(), 0.375, 1e-15);
}

TEST(DooSabin, CarriesTextureCoordinatesAndColours) {
  // UVs equal to the positions on a flat sheet stay equal to them (every new point is an affine
  // combination of its face's corners), and colours follow the same weights.
  HalfedgeMesh grid = make_grid(4, 3, 1.0, 1.0, true);
  auto uv = grid.add_halfedge_property<Vec2>("h:texcoord");
  for (HalfedgeId h : grid.halfedges())
    if (!grid.is_boundary(h)) uv[h] = grid.position(grid.to_vertex(h)).head<2>();
  auto colour = grid.add_vertex_property<Eigen::Vector3f>("v:color");
  for (VertexId v : grid.vertices())
    colour[v] = Eigen::Vector3f(float(grid.position(v).x()), 0.5f, float(grid.position(v).y()));
  for (const auto boundary : {SubdivisionBoundary::Smooth, SubdivisionBoundary::Fixed}) {
    const HalfedgeMesh fine = subdivide_doo_sabin(grid, levels(2, 0, boundary), quiet);
    const auto t = fine.get_halfedge_property<Vec2>("h:texcoord");
    const auto c = fine.get_vertex_property<Eigen::Vector3f>("v:color");
    ASSERT_TRUE(t && c);
    for (HalfedgeId h : fine.halfedges())
      if (!fine.is_boundary(h)) {
        EXPECT_LT((t[h] - fine.position(fine.to_vertex(h)).head<2>()).norm(), 1e-14);
      }
    for (VertexId v : fine.vertices()) EXPECT_NEAR(c[v].x(), float(fine.position(v).x()), 1e-6);
  }
}

TEST(Sqrt3, CarriesTextureCoordinatesAndColours) {
  // On a flat triangulated grid one level moves no vertex off the plane's linear UVs (interior
  // rings are symmetric, boundaries wait for the second level): every corner's UV, taken from
  // the chart of the face it came from, is its vertex's position, and so is v:texcoord.
  HalfedgeMesh grid = make_grid(5, 4, 1.0, 1.0, false);
  auto uv = grid.add_halfedge_property<Vec2>("h:texcoord");
  for (HalfedgeId h : grid.halfedges())
    if (!grid.is_boundary(h)) uv[h] = grid.position(grid.to_vertex(h)).head<2>();
  auto vt = grid.add_vertex_property<Vec2>("v:texcoord");
  for (VertexId v : grid.vertices()) vt[v] = grid.position(v).head<2>();
  const HalfedgeMesh fine = subdivide_sqrt3(grid, levels(1), quiet);
  const auto t = fine.get_halfedge_property<Vec2>("h:texcoord");
  const auto ft = fine.get_vertex_property<Vec2>("v:texcoord");
  ASSERT_TRUE(t && ft);
  for (HalfedgeId h : fine.halfedges())
    if (!fine.is_boundary(h)) {
      EXPECT_LT((t[h] - fine.position(fine.to_vertex(h)).head<2>()).norm(), 1e-14);
    }
  for (VertexId v : fine.vertices()) EXPECT_LT((ft[v] - fine.position(v).head<2>()).norm(), 1e-14);
}
