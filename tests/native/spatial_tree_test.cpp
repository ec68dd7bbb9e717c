// The trees a user sees (k-d tree, octree) answer random k-nearest and radius queries exactly
// as brute force does, ties by index, on uniform, clustered, duplicated, flat and far-off
// points; their nodes hold their points and keep within their leaf size; and the search
// opens a small part of the tree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/closest_point.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "core/spatial/bsp_tree.h"
#include "core/spatial/obb_tree.h"
#include "core/spatial/point_tree.h"
#include "core/spatial/surface_walk.h"
#include "core/spatial/triangle_bvh.h"
#include "test_util.h"

using namespace polylab;

namespace {

double d2(const Vec3& p, const Vec3& q) {
  const double x = p.x() - q.x(), y = p.y() - q.y(), z = p.z() - q.z();
  return x * x + y * y + z * z;
}

std::vector<uint32_t> brute_knn(const std::vector<Vec3>& p, const Vec3& q, size_t k) {
  std::vector<std::pair<double, uint32_t>> all;
  for (uint32_t i = 0; i < p.size(); ++i) all.emplace_back(d2(p[i], q), i);
  std::sort(all.begin(), all.end());
  std::vector<uint32_t> out;
  for (size_t i = 0; i < std::min(k, all.size()); ++i) out.push_back(all[i].second);
  return out;
}

std::vector<uint32_t> brute_within(const std::vector<Vec3>& p, const Vec3& q, double r) {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < p.size(); ++i)
    if (d2(p[i], q) <= r * r) out.push_back(i);
  return out;
}

std::vector<std::pair<const char*, std::vector<Vec3>>> point_sets() {
  Random random(31);
  std::vector<Vec3> uniform, clustered, flat, far;
  for (int i = 0; i < 4000; ++i) {
    const double x = random.uniform(), y = random.uniform(), z = random.uniform();
    uniform.emplace_back(x, 2 * y, 0.5 * z);
    flat.emplace_back(x, y, 0.0);
    far.emplace_back(1e9 + x, -1e9 + y, 1e9 + z);
  }
  for (int c = 0; c < 8; ++c) {
    const double cx = random.uniform(), cy = random.uniform(), cz = random.uniform();
    for (int i = 0; i < 400; ++i) {
      const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
      clustered.emplace_back(cx + 0.01 * x * x * x, cy + 0.01 * y * y * y, cz + 0.01 * z);
    }
  }
  for (int i = 0; i < 800; ++i) clustered.push_back(clustered[size_t(i) * 3]);  // duplicates
  return {{"uniform", uniform}, {"clustered", clustered}, {"flat", flat}, {"far", far}};
}

}  // namespace

TEST(PointTree, AnswersAsBruteForceDoesAndHoldsItsPoints) {
  Random random(32);
  for (const auto& [name, points] : point_sets())
    for (const PointTreeKind kind : {PointTreeKind::KdTree, PointTreeKind::Octree})
      for (const size_t leaf_size : {size_t(1), size_t(16)}) {
        SCOPED_TRACE(std::string(name) + (kind == PointTreeKind::KdTree ? " kd" : " octree") +
                     " leaf " + std::to_string(leaf_size));
        PointTreeParams params;
        params.kind = kind;
        params.leaf_size = leaf_size;
        params.max_depth = 24;
        const PointTree tree(points, params);
        // Every point in exactly one leaf, inside its box; leaves within their size unless
        // at the depth limit (duplicates can be split no further).
        size_t in_leaves = 0;
        for (const auto& n : tree.nodes()) {
          if (n.first_child != PointTree::kNone) continue;
          in_leaves += n.count;
          if (n.depth < params.max_depth) {
            EXPECT_LE(n.count, leaf_size);
          }
          for (uint32_t j = n.first; j < n.first + n.count; ++j) {
            const Vec3& p = points[tree.order()[j]];
            ASSERT_TRUE((p.array() >= n.lo.array()).all() && (p.array() <= n.hi.array()).all());
          }
        }
        EXPECT_EQ(in_leaves, points.size());
        const TreeStats stats = tree.stats();
        EXPECT_EQ(stats.nodes, tree.nodes().size());
        EXPECT_LE(stats.depth, params.max_depth);
        size_t opened = 0;
        for (int query = 0; query < 60; ++query) {
          const Vec3& base = points[random.below(points.size())];
          const double x = random.uniform(-1, 1), y = random.uniform(-1, 1),
                       z = random.uniform(-1, 1);
          const Vec3 q = base + 0.05 * Vec3(x, y, z);
          for (const size_t k : {size_t(1), size_t(7), size_t(40)}) {
            std::vector<uint32_t> visited;
            ASSERT_EQ(tree.knn(q, k, &visited), brute_knn(points, q, k));
            opened += visited.size();
          }
          const double r = 0.002 + 0.05 * random.uniform();
          ASSERT_EQ(tree.within(q, r), brute_within(points, q, r));
        }
        // The search opens a small part of the tree (here under a tenth on average).
        EXPECT_LT(double(opened) / (60 * 3), 0.1 * double(tree.nodes().size()));
      }
}

TEST(PointTree, BreaksTiesOnALatticeByIndex) {
  // A lattice in reverse order, queried at lattice points and half-way between them: many
  // points at one distance, and box sides through the points.
  std::vector<Vec3> lattice;
  for (int i = 15; i >= 0; --i)
    for (int j = 15; j >= 0; --j)
      for (int k = 15; k >= 0; --k) lattice.emplace_back(i / 16.0, j / 16.0, k / 16.0);
  for (const PointTreeKind kind : {PointTreeKind::KdTree, PointTreeKind::Octree}) {
    PointTreeParams params;
    params.kind = kind;
    params.leaf_size = 4;
    const PointTree tree(lattice, params);
    Random random(33);
    for (int query = 0; query < 300; ++query) {
      const Vec3 q(double(random.below(32)) / 32, double(random.below(32)) / 32,
                   double(random.below(32)) / 32);
      for (const size_t k : {size_t(1), size_t(6), size_t(27)})
        ASSERT_EQ(tree.knn(q, k), brute_knn(lattice, q, k));
      ASSERT_EQ(tree.within(q, 1.0 / 16), brute_within(lattice, q, 1.0 / 16));
    }
  }
}

TEST(PointTree, RefusesWhatItCannotBuild) {
  PointTreeParams params;
  params.leaf_size = 0;
  EXPECT_NE(error_of([&] { PointTree({{0, 0, 0}}, params); }).find("leaf size"), std::string::npos);
  EXPECT_NE(error_of([] {
              PointTree({{0, 0, 0}, {0, std::nan(""), 0}}, {});
            }).find("point 1"),
            std::string::npos);
  const PointTree empty({}, {});
  EXPECT_TRUE(empty.knn(Vec3::Zero(), 3).empty());
  EXPECT_EQ(empty.stats().leaves, 1u);
}

namespace {

OpResult run_knn(Model& m, std::vector<std::pair<std::string, std::string>> params) {
  return run_op(m, "points.knn", std::move(params));
}

}  // namespace

TEST(KnnOperation, DistancesAreTheKthNeighboursAndTheDensityCountsPointsPerArea) {
  // A scan-like sampling of the unit sphere, uneven (a denser cap), with copies of points.
  Random random(34);
  std::vector<Vec3> points;
  while (points.size() < 6000) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
    const double r = std::sqrt(x * x + y * y + z * z);
    if (r > 1 || r < 1e-3) continue;
    if (z / r < 0.5 && random.uniform() < 0.5) continue;  // the cap z > 0.5 is twice as dense
    points.emplace_back(x / r, y / r, z / r);
  }
  for (int i = 0; i < 30; ++i) points.push_back(points[size_t(i)]);
  Model cloud;
  for (const Vec3& p : points) cloud.mesh.new_vertex(p);
  const OpResult r = run_knn(cloud, {{"k", "6"}});
  const auto& distance = cloud.mesh.vertex_property<double>("v:knn_distance").vector();
  const auto& density = cloud.mesh.vertex_property<double>("v:density").vector();
  for (uint32_t i = 0; i < 200; ++i) {  // the 6th nearest other point, by brute force
    std::vector<double> d;
    for (uint32_t j = 0; j < points.size(); ++j)
      if (j != i) d.push_back(std::sqrt(d2(points[i], points[j])));
    std::nth_element(d.begin(), d.begin() + 5, d.end());
    ASSERT_DOUBLE_EQ(distance[i], d[5]);
  }
  // The density tells the cap from the rest: about twice, where the sampling is twice.
  double cap = 0, rest = 0;
  size_t in_cap = 0, in_rest = 0;
  for (uint32_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(std::isfinite(density[i]));
    if (points[i].z() > 0.6) cap += density[i], ++in_cap;
    if (points[i].z() < 0.4) rest += density[i], ++in_rest;
  }
  EXPECT_NEAR((cap / in_cap) / (rest / in_rest), 2.0, 0.25);
  // And its scale: points per unit area (the sphere's area is 4 pi).
  const double expected_rest = double(in_rest) / (2 * M_PI * 1.4);  // z in [-1, 0.4]
  EXPECT_NEAR(rest / in_rest / expected_rest, 1.0, 0.25);
  EXPECT_EQ(r.figures.at("coincident_points"), 0);  // six neighbours: a copy is only one
  EXPECT_LT(r.figures.at("nodes_visited_per_query").get<double>(), 60);

  // More neighbours than points: refused with a message, the model unchanged.
  Model few;
  for (int i = 0; i < 5; ++i) few.mesh.new_vertex(Vec3(i, 0, 0));
  EXPECT_NE(error_of([&] {
              run_knn(few, {{"k", "8"}});
            }).find("at least 9 points"),
            std::string::npos);
  EXPECT_FALSE(few.mesh.has_vertex_property("v:knn_distance"));
}

namespace {

// Moller-Trumbore against one triangle: the ray parameter, or infinity.
double ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return INFINITY;
  const Vec3 s = o - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return INFINITY;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return INFINITY;
  const double t = e2.dot(q) / det;
  return t > 0 ? t : INFINITY;
}

}  // namespace

TEST(TriangleBvh, PicksTheFirstTriangleOnARayAsBruteForceDoes) {
  // A bumpy torus (quads, fan-triangulated by the BVH), rays from all around at random.
  HalfedgeMesh mesh = make_torus(1.0, 0.4, 96, 48);
  Random random(35);
  for (VertexId v : mesh.vertices()) {
    const double bump = random.uniform(-0.01, 0.01);
    mesh.position(v) *= 1 + bump;
  }
  std::vector<std::array<Vec3, 3>> triangles;
  for (FaceId f : mesh.faces()) {
    std::vector<Vec3> corner;
    for (VertexId v : mesh.vertices(f)) corner.push_back(mesh.position(v));
    for (size_t k = 1; k + 1 < corner.size(); ++k)
      triangles.push_back({corner[0], corner[k], corner[k + 1]});
  }
  const TriangleBvh bvh(mesh);
  size_t hits = 0;
  for (int ray = 0; ray < 400; ++ray) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
    const Vec3 origin = 3 * Vec3(x, y, z);
    const double tx = random.uniform(-1.4, 1.4), ty = random.uniform(-1.4, 1.4),
                 tz = random.uniform(-0.4, 0.4);
    const Vec3 direction = (Vec3(tx, ty, tz) - origin).normalized();
    double nearest = INFINITY;
    for (const auto& t : triangles)
      nearest = std::min(nearest, ray_triangle(origin, direction, t[0], t[1], t[2]));
    const TriangleBvh::Hit hit = bvh.raycast(origin, direction);
    if (std::isinf(nearest)) {
      EXPECT_TRUE(std::isinf(hit.distance));
      continue;
    }
    ++hits;
    ASSERT_NEAR(hit.distance, nearest, 1e-12);
    EXPECT_NEAR((hit.point - (origin + nearest * direction)).norm(), 0, 1e-12);
  }
  EXPECT_GT(hits, 150u);  // most rays aim at the torus
}

TEST(SurfaceWalk, FindsTheBvhsClosestPointForPointsMovedAlongANoisyOpenScan) {
  // The remesher's case: a point on the surface (at a vertex) moved along it by up to half an
  // edge, and off it by a little, walks from a triangle at that vertex. The bunny (a real
  // scan) gets two holes, as scans have, and noise makes it rough.
  HalfedgeMesh mesh = rough_open_bunny();
  const double edge = edge_length_stats(mesh).mean;
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const TriangleBvh bvh(mesh);
  const SurfaceWalk walk(mesh);
  ASSERT_EQ(walk.size(), mesh.n_faces());
  Random random(7);
  size_t same = 0, queries = 0, moved = 0, boundary = 0;
  for (VertexId v : mesh.vertices()) {
    Vec3 tangent = normals[v.idx()].cross(Vec3(random.normal(), random.normal(), random.normal()));
    tangent.normalize();
    const Vec3 p = mesh.position(v) + random.uniform(0, 0.5 * edge) * tangent +
                   0.05 * edge * random.normal() * normals[v.idx()];
    const uint32_t start = walk.triangle_at(v.idx());
    ASSERT_LT(start, walk.size());
    const SurfaceWalk::Hit walked = walk.closest_from(p, start);
    const TriangleBvh::Hit global = bvh.closest(p);
    ++queries;
    ASSERT_TRUE(walked.converged);
    ASSERT_LT(walked.triangle, walk.size());
    EXPECT_NEAR(walked.distance2, (walked.point - p).squaredNorm(), 1e-15);
    // Never nearer than the nearest point there is.
    EXPECT_GE(std::sqrt(walked.distance2), global.distance - 1e-12);
    if (std::abs(std::sqrt(walked.distance2) - global.distance) < 1e-12) ++same;
    moved += walked.triangle != start;
    boundary += mesh.is_boundary(v);
  }
  EXPECT_GT(boundary, 10u);  // the holes' rims are among the starts
  // Most points leave their start triangle, and all but a few that stop at a local minimum
  // of the rough scan's distance (above a valley) end where the BVH's exhaustive search does.
  EXPECT_GT(moved, queries / 2);
  EXPECT_GE(same, queries * 95 / 100) << same << " of " << queries;
}

TEST(SurfaceWalk, StaysOnTheSheetItStartsOnAndRefusesAMeshWithHoles) {
  // Two parallel grids 0.1 apart: a point 0.04 above the lower one, walking from the upper one,
  // ends on the upper one (its own sheet), although the lower one is nearer.
  PolygonSoup soup = to_soup(make_grid(10, 10));
  const uint32_t lower_vertices = uint32_t(soup.positions.size());
  const size_t lower_faces = soup.face_offsets.size() - 1;
  for (uint32_t i = 0; i < lower_vertices; ++i)
    soup.positions.push_back(soup.positions[i] + Vec3(0, 0, 0.1));
  for (size_t f = 0; f < lower_faces; ++f) {
    for (uint32_t k = soup.face_offsets[f]; k < soup.face_offsets[f + 1]; ++k)
      soup.face_vertices.push_back(soup.face_vertices[k] + lower_vertices);
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  }
  HalfedgeMesh mesh = build_mesh(soup).mesh;
  const SurfaceWalk walk(mesh);
  const Vec3 p(0.52, 0.47, 0.04);
  const SurfaceWalk::Hit on_upper = walk.closest_from(p, uint32_t(lower_faces));
  EXPECT_TRUE(on_upper.converged);
  EXPECT_GE(on_upper.triangle, lower_faces);
  EXPECT_NEAR(on_upper.point.z(), 0.1, 1e-12);
  EXPECT_NEAR((on_upper.point - Vec3(0.52, 0.47, 0.1)).norm(), 0, 1e-12);
  const SurfaceWalk::Hit on_lower = walk.closest_from(p, 0);
  EXPECT_LT(on_lower.triangle, lower_faces);
  EXPECT_NEAR((on_lower.point - Vec3(0.52, 0.47, 0)).norm(), 0, 1e-12);
  // Beyond the rim: the closest point is on the boundary edge.
  const SurfaceWalk::Hit outside = walk.closest_from(Vec3(1.3, 0.25, 0.02), 0);
  EXPECT_TRUE(outside.converged);
  EXPECT_NEAR((outside.point - Vec3(1, 0.25, 0)).norm(), 0, 1e-12);
  // A bad start is no hit; a step bound too small to arrive is reported.
  EXPECT_EQ(walk.closest_from(p, uint32_t(walk.size())).triangle, UINT32_MAX);
  EXPECT_FALSE(walk.closest_from(Vec3(0.95, 0.95, 0), 0, 2).converged);
  mesh.delete_face(FaceId(3));
  EXPECT_THROW(SurfaceWalk{mesh}, std::logic_error);
}

TEST(SpatialOperations, EachLevelsBoxesCoverTheModel) {
  // The view draws, at depth d, the boxes at d and the leaves above it: together they must
  // hold every point (k-d tree, octree) or every face (the BVH), at every depth.
  for (const char* op :
       {"spatial.kdtree", "spatial.octree", "spatial.aabb_tree", "spatial.obb_tree"}) {
    SCOPED_TRACE(op);
    Model m{make_sample("scan-torus"), {}};
    if (std::string(op).find("_tree") != std::string::npos) m = Model{make_sample("bunny"), {}};
    const Operation& o = registry().get(op);
    const OpResult r =
        run_operation(m, o, o.parse(std::vector<std::pair<std::string, std::string>>{}), quiet);
    const std::vector<float>& boxes = r.overlay.boxes;
    ASSERT_EQ(boxes.size() % 14, 0u);
    ASSERT_GT(boxes.size(), 14u);
    std::vector<Vec3> targets;
    if (m.mesh.n_faces() == 0) {
      for (VertexId v : m.mesh.vertices()) targets.push_back(m.mesh.position(v));
    } else {
      for (FaceId f : m.mesh.faces()) {
        Vec3 c = Vec3::Zero();
        int n = 0;
        for (VertexId v : m.mesh.vertices(f)) c += m.mesh.position(v), ++n;
        targets.push_back(c / n);
      }
    }
    const int deepest = r.figures.at("depth").get<int>();
    for (int depth = 0; depth <= deepest; ++depth)
      for (const Vec3& p : targets) {
        bool inside = false;
        for (size_t b = 0; b < boxes.size() && !inside; b += 14) {
          const int level = int(boxes[b + 12]);
          const bool leaf = (uint32_t(boxes[b + 13]) & Overlay::kLeaf) != 0;
          if (!(level == depth || (leaf && level < depth))) continue;
          // Inside when the offset from the centre projects within each half axis (the boxes
          // are single precision: a little slack).
          const Vec3 d = p - Vec3(boxes[b], boxes[b + 1], boxes[b + 2]);
          inside = true;
          for (int k = 0; k < 3; ++k) {
            const Vec3 a(boxes[b + 3 + 3 * k], boxes[b + 4 + 3 * k], boxes[b + 5 + 3 * k]);
            inside = inside && std::abs(d.dot(a)) <= a.squaredNorm() + 1e-5 * (1 + a.norm());
          }
        }
        ASSERT_TRUE(inside) << "depth " << depth;
      }
  }
}

TEST(ObbTree, ClosestPointsAsBruteForceAndTighterBoxesThanAxisAligned) {
  // A torus turned 30 degrees about two axes, so no part of it lines up with the axes.
  HalfedgeMesh mesh = make_torus(1.0, 0.3, 64, 32);
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(0.5236, Vec3::UnitX()) * Eigen::AngleAxisd(0.5236, Vec3::UnitY()))
          .toRotationMatrix();
  for (VertexId v : mesh.vertices()) mesh.position(v) = turn * mesh.position(v);
  const ObbTree tree(mesh, {});
  std::vector<std::array<Vec3, 3>> triangles;
  for (FaceId f : mesh.faces()) {
    std::vector<Vec3> c;
    for (VertexId v : mesh.vertices(f)) c.push_back(mesh.position(v));
    for (size_t k = 1; k + 1 < c.size(); ++k) triangles.push_back({c[0], c[k], c[k + 1]});
  }
  Random random(37);
  for (int q = 0; q < 300; ++q) {
    const double x = random.uniform(-2, 2), y = random.uniform(-2, 2), z = random.uniform(-1, 1);
    const Vec3 p(x, y, z);
    double best = INFINITY;
    for (const auto& t : triangles)
      best = std::min(best, (closest_point_on_triangle(p, t[0], t[1], t[2]) - p).norm());
    double got = 0;
    tree.closest(p, &got);
    ASSERT_NEAR(got, best, 1e-12);
  }
  // Leaves hold few triangles (the boxes holding them: SpatialOperations above).
  for (const auto& n : tree.nodes()) {
    if (n.left == ObbTree::kNone) {
      EXPECT_LE(n.count, 8u);
    }
  }
  Model m{mesh, {}};
  const Operation& o = registry().get("spatial.obb_tree");
  const OpResult r =
      run_operation(m, o, o.parse(std::vector<std::pair<std::string, std::string>>{}), quiet);
  EXPECT_LT(r.figures.at("leaf_volume_vs_aabb").get<double>(), 0.6);
}

TEST(ClosestPointOperation, SegmentsEndOnTheMeshAndDistancesMatchBruteForce) {
  // A bumpy sphere mesh, and a noisy scan of it offset a little: the segments run from each
  // scan point to its closest point on the mesh.
  Model mesh{make_icosphere(1.0, 3), {}};
  Model scan;
  Random random(38);
  for (int i = 0; i < 3000; ++i) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1), z = random.uniform(-1, 1);
    const double r = std::sqrt(x * x + y * y + z * z);
    if (r > 1 || r < 1e-3) continue;
    scan.mesh.new_vertex(Vec3(x, y, z) * ((1.02 + 0.01 * random.uniform()) / r));
  }
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return scan; };
  const Operation& o = registry().get("spatial.closest_point");
  const OpResult r = run_operation(
      mesh, o, o.parse(std::vector<std::pair<std::string, std::string>>{{"other", "scan"}}), quiet,
      &resolver);
  std::vector<std::array<Vec3, 3>> triangles;
  for (FaceId f : mesh.mesh.faces()) {
    std::vector<Vec3> c;
    for (VertexId v : mesh.mesh.vertices(f)) c.push_back(mesh.mesh.position(v));
    triangles.push_back({c[0], c[1], c[2]});
  }
  const std::vector<float>& segments = r.overlay.segments;
  // One segment per point, and the drawn search's again, marked, last.
  ASSERT_EQ(segments.size(), Overlay::kSegmentStride * (scan.mesh.n_vertices() + 1));
  const size_t query = r.figures.at("query_point").get<size_t>();
  const float* marked = &segments[segments.size() - Overlay::kSegmentStride];
  EXPECT_EQ(marked[6], float(Overlay::kMarked));
  for (int k = 0; k < 6; ++k) EXPECT_EQ(marked[k], segments[Overlay::kSegmentStride * query + k]);
  // The boxes the search opened are marked; the leaf holding the closest point is one of them.
  const std::vector<float>& boxes = r.overlay.boxes;
  ASSERT_EQ(boxes.size() / Overlay::kBoxStride, r.figures.at("query_nodes_visited").get<size_t>());
  EXPECT_LT(boxes.size() / Overlay::kBoxStride, mesh.mesh.n_faces() / 4);
  const Vec3 found(marked[3], marked[4], marked[5]);
  bool held = false;
  for (size_t b = 0; b < boxes.size(); b += Overlay::kBoxStride) {
    EXPECT_TRUE(uint32_t(boxes[b + 13]) & Overlay::kMarked);
    const Vec3 centre(boxes[b], boxes[b + 1], boxes[b + 2]),
        half(boxes[b + 3], boxes[b + 7], boxes[b + 11]);
    held = held || ((uint32_t(boxes[b + 13]) & Overlay::kLeaf) &&
                    ((found - centre).cwiseAbs() - half).maxCoeff() <= 1e-5);
  }
  EXPECT_TRUE(held);
  double sum2 = 0;
  for (size_t s = 0; s + Overlay::kSegmentStride < segments.size(); s += Overlay::kSegmentStride) {
    const Vec3 from(segments[s], segments[s + 1], segments[s + 2]),
        to(segments[s + 3], segments[s + 4], segments[s + 5]);
    double best = INFINITY;
    for (const auto& t : triangles)
      best = std::min(best, (closest_point_on_triangle(from, t[0], t[1], t[2]) - from).norm());
    EXPECT_NEAR((to - from).norm(), best, 1e-6);  // single-precision segments
    sum2 += best * best;
  }
  EXPECT_NEAR(r.figures.at("rms_distance").get<double>(),
              std::sqrt(sum2 / double(scan.mesh.n_vertices())), 1e-6);
  // Each vertex's distance to the scan, by brute force.
  const auto& field = mesh.mesh.vertex_property<double>("v:distance_to_other").vector();
  for (VertexId v : mesh.mesh.vertices()) {
    double best = INFINITY;
    for (VertexId w : scan.mesh.vertices())
      best = std::min(best, (scan.mesh.position(w) - mesh.mesh.position(v)).norm());
    ASSERT_NEAR(field[v.idx()], best, 1e-12);
  }
  // An other model without points: a message, the mesh unchanged.
  Model empty;
  const ModelResolver none = [&](const std::string&) -> const Model& { return empty; };
  Model before = mesh;
  EXPECT_NE(error_of([&] {
              run_operation(
                  before, o,
                  o.parse(std::vector<std::pair<std::string, std::string>>{{"other", "x"}}), quiet,
                  &none);
            }).find("no points"),
            std::string::npos);
}

TEST(BspTree, CastsRaysAsBruteForceDoesAndClipsEachPlaneToItsCell) {
  // A noisy open scan-like mesh (the bunny, jittered) and a bumpy torus: rays from all around.
  for (const char* sample : {"bunny", "torus"}) {
    SCOPED_TRACE(sample);
    HalfedgeMesh mesh = make_sample(sample);
    Random random(39);
    double size = 0;
    for (VertexId v : mesh.vertices()) size = std::max(size, mesh.position(v).norm());
    for (VertexId v : mesh.vertices())
      mesh.position(v) +=
          0.002 * size * Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
    const BspTree tree(mesh, {});
    const auto& triangles = tree.triangles();
    const BspTree::Stats stats = tree.stats();
    EXPECT_GT(stats.leaves, triangles.size() / 64);
    EXPECT_LE(stats.max_leaf_size, 64u);
    size_t hits = 0, visited_total = 0;
    for (int r = 0; r < 600; ++r) {
      const Vec3 origin =
          2 * size * Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
      const Vec3 aim =
          0.5 * size * Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
      const Vec3 direction = (aim - origin).normalized();
      double nearest = INFINITY;
      uint32_t first = BspTree::kNone;
      for (uint32_t t = 0; t < triangles.size(); ++t) {
        const double hit =
            ray_triangle(origin, direction, triangles[t][0], triangles[t][1], triangles[t][2]);
        if (hit < nearest) nearest = hit, first = t;
      }
      std::vector<uint32_t> visited;
      const BspTree::Hit hit = tree.raycast(origin, direction, &visited);
      visited_total += visited.size();
      if (std::isinf(nearest)) {
        EXPECT_TRUE(std::isinf(hit.t));
        continue;
      }
      ++hits;
      ASSERT_NEAR(hit.t, nearest, 1e-12 * size);
      ASSERT_EQ(hit.triangle, first);
    }
    EXPECT_GT(hits, 100u);
    // The search opens few of the cells.
    EXPECT_LT(double(visited_total) / 600, 0.2 * double(stats.nodes));
    // Each plane's polygon lies in its plane and on its side of every plane above it.
    const auto polygons = tree.plane_polygons();
    const auto& nodes = tree.nodes();
    std::vector<std::vector<std::pair<uint32_t, bool>>> above(nodes.size());  // node, front?
    size_t missed = 0;  // planes of a triangle held whole by a cell it only nearly meets
    for (uint32_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i].leaf()) {
        EXPECT_TRUE(polygons[i].empty());
        continue;
      }
      missed += polygons[i].size() < 3;
      for (const Vec3& c : polygons[i]) {
        EXPECT_NEAR(nodes[i].normal.dot(c), nodes[i].offset, 1e-9 * size);
        for (const auto& [a, front] : above[i]) {
          const double s = nodes[a].normal.dot(c) - nodes[a].offset;
          EXPECT_GE(front ? s : -s, -1e-9 * size);
        }
      }
      for (const auto& [child, front] : {std::pair{nodes[i].front, true}, {nodes[i].back, false}}) {
        above[child] = above[i];
        above[child].emplace_back(i, front);
      }
    }
    EXPECT_LT(missed, (stats.nodes - stats.leaves) / 100 + 1);
    // A point lands in a leaf on its side of every plane above.
    for (int q = 0; q < 200; ++q) {
      const Vec3 p =
          size * Vec3(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1));
      const uint32_t leaf = tree.locate(p);
      ASSERT_TRUE(nodes[leaf].leaf());
      for (const auto& [a, front] : above[leaf])
        EXPECT_EQ(nodes[a].normal.dot(p) - nodes[a].offset >= 0, front);
    }
  }
}

TEST(SpatialOperations, BspDrawsOnePolygonPerPlaneAndKnnMarksTheNodesItsSearchOpened) {
  Model bunny{make_sample("bunny"), {}};
  const OpResult bsp = run_op(bunny, "spatial.bsp", {});
  size_t polygons = 0;
  for (size_t at = 0; at < bsp.overlay.planes.size(); ++polygons)
    at += 3 + 3 * size_t(bsp.overlay.planes[at + 2]);
  const size_t planes =
      bsp.figures.at("nodes").get<size_t>() - bsp.figures.at("leaves").get<size_t>();
  EXPECT_LE(polygons, planes);
  EXPECT_GT(polygons, planes * 99 / 100);

  // The marked boxes are the nodes the drawn search opened: every one holds a neighbour or is
  // nearer the query than the k-th neighbour, and the segments reach the k neighbours.
  Model scan{make_sample("scan-torus"), {}};
  const OpResult knn = run_op(scan, "points.knn", {{"k", "6"}, {"query", "17"}});
  const Vec3 q = scan.mesh.position(VertexId(17));
  const double kth = scan.mesh.vertex_property<double>("v:knn_distance")[VertexId(17)];
  const auto& segments = knn.overlay.segments;
  ASSERT_EQ(segments.size(), 6 * Overlay::kSegmentStride);
  for (size_t s = 0; s < segments.size(); s += Overlay::kSegmentStride) {
    EXPECT_NEAR((Vec3(segments[s], segments[s + 1], segments[s + 2]) - q).norm(), 0, 1e-6);
    EXPECT_LE((Vec3(segments[s + 3], segments[s + 4], segments[s + 5]) - q).norm(), kth + 1e-6);
  }
  size_t marked = 0, boxes = knn.overlay.box_count();
  for (size_t b = 0; b < knn.overlay.boxes.size(); b += Overlay::kBoxStride) {
    const auto& x = knn.overlay.boxes;
    if (!(uint32_t(x[b + 13]) & Overlay::kMarked)) continue;
    ++marked;
    const Vec3 centre(x[b], x[b + 1], x[b + 2]), half(x[b + 3], x[b + 7], x[b + 11]);
    const Vec3 outside = ((q - centre).cwiseAbs() - half).cwiseMax(0.0);
    EXPECT_LE(outside.norm(), kth * (1 + 1e-5) + 1e-6);
  }
  EXPECT_EQ(knn.figures.at("query_nodes_visited").get<size_t>(), marked);
  EXPECT_GT(marked, 3u);
  EXPECT_LT(marked, boxes / 4);
  EXPECT_NE(error_of([&] {
              run_op(scan, "points.knn", {{"query", "99999999"}});
            }).find("no vertex"),
            std::string::npos);
}
