// Halfedge mesh: construction, non-manifold handling, properties, circulators, topology,
// measures.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/locality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/mesh/topology.h"
#include "core/mesh/validity.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

HalfedgeMesh tetrahedron() {
  return mesh_from_polygons({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                            {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}});
}

PolygonSoup soup_of(const std::vector<Vec3>& p, const std::vector<std::vector<uint32_t>>& faces) {
  PolygonSoup soup;
  soup.positions = p;
  for (const auto& f : faces) soup.add_face(f.begin(), f.end());
  return soup;
}

std::string build_error(const PolygonSoup& soup) {
  try {
    build_mesh(soup, {NonManifoldPolicy::Reject});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Build, TetrahedronIsClosedGenusZero) {
  HalfedgeMesh m = tetrahedron();
  EXPECT_MESH_VALID(m);
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(m.n_edges(), 6u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(euler_characteristic(m), 2);
  EXPECT_EQ(genus(m), 0);
  EXPECT_TRUE(boundary_loops(m).empty());
  EXPECT_GT(enclosed_volume(m), 0) << "faces must point outward";
  EXPECT_NEAR(enclosed_volume(m), 1.0 / 6.0, 1e-15);
}

TEST(Build, KeepsVertexAndFaceOrder) {
  HalfedgeMesh m = make_cube(2.0, 3, true);
  PolygonSoup a = to_soup(m);
  PolygonSoup b = to_soup(build_mesh(a).mesh);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.face_offsets, b.face_offsets);
  EXPECT_EQ(a.face_vertices, b.face_vertices);
}

TEST(Build, PolygonMeshWithBoundary) {
  // Two quads and a pentagon forming an open strip.
  PolygonSoup soup = soup_of({{0, 0, 0},
                              {1, 0, 0},
                              {2, 0, 0},
                              {3, 0, 0},
                              {0, 1, 0},
                              {1, 1, 0},
                              {2, 1, 0},
                              {3, 1, 0},
                              {2.5, 1.5, 0}},
                             {{0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 8, 6}});
  BuildResult r = build_mesh(soup, {NonManifoldPolicy::Reject});
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_TRUE(r.report.manifold());
  EXPECT_EQ(r.mesh.n_faces(), 3u);
  EXPECT_EQ(r.mesh.valence(FaceId(2)), 5u);
  EXPECT_EQ(boundary_loops(r.mesh).size(), 1u);
  EXPECT_EQ(boundary_loops(r.mesh)[0].size(), 9u);
  EXPECT_EQ(genus(r.mesh), 0);
  EXPECT_TRUE(r.mesh.is_boundary(VertexId(0)));
  EXPECT_NEAR(surface_area(r.mesh), 3.0 + 0.25, 1e-12);
}

TEST(Build, RejectsOutOfRangeAndShortFaces) {
  EXPECT_NE(build_error(soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 7}}))
                .find("face 0 uses vertex 7 but there are only 3 vertices"),
            std::string::npos);
  EXPECT_NE(build_error(soup_of({{0, 0, 0}, {1, 0, 0}}, {{0, 1}})).find("at least 3"),
            std::string::npos);
  // Even Split mode refuses out-of-range indices: there is nothing sensible to repair.
  EXPECT_THROW(build_mesh(soup_of({{0, 0, 0}}, {{0, 1, 2}})), InputError);
}

TEST(Build, NonManifoldEdgeRejectedOrCut) {
  // Three triangles around edge (0, 1).
  PolygonSoup soup = soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}},
                             {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_NE(build_error(soup).find("edge (0, 1) is shared by 3 faces (0, 1, 2)"), std::string::npos)
      << build_error(soup);
  BuildResult r = build_mesh(soup, {NonManifoldPolicy::Split});
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.report.non_manifold_edges, 1u);
  EXPECT_FALSE(r.report.manifold());
  EXPECT_EQ(r.mesh.n_faces(), 3u);
  // The third face is cut loose; its copies of vertices 0 and 1 are new vertices.
  EXPECT_EQ(r.mesh.n_vertices(), 7u);
  EXPECT_EQ(r.vertex_origin.size(), 7u);
  EXPECT_EQ(connected_components(r.mesh).count, 2u);
}

TEST(Build, InconsistentOrientationRejectedOrCut) {
  PolygonSoup soup = soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 1, 3}});
  EXPECT_NE(build_error(soup).find("inconsistent"), std::string::npos) << build_error(soup);
  BuildResult r = build_mesh(soup);
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.report.inconsistent_edges, 1u);
  EXPECT_EQ(r.mesh.n_faces(), 2u);
}

TEST(Build, NonManifoldVertexRejectedOrSplit) {
  // A bowtie: two triangles touching only at vertex 0.
  PolygonSoup soup =
      soup_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
  EXPECT_NE(build_error(soup).find("vertex 0 is non-manifold"), std::string::npos)
      << build_error(soup);
  BuildResult r = build_mesh(soup);
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(r.report.non_manifold_vertices, 1u);
  EXPECT_EQ(r.report.added_vertices, 1u);
  EXPECT_EQ(r.mesh.n_vertices(), 6u);
  EXPECT_EQ(r.vertex_origin[5], 0u);
  EXPECT_EQ(r.mesh.position(VertexId(5)), r.mesh.position(VertexId(0)));
  EXPECT_EQ(connected_components(r.mesh).count, 2u);
  EXPECT_EQ(boundary_loops(r.mesh).size(), 2u);
}

TEST(Build, ConeOfTwoClosedFansIsSplit) {
  // Two tetrahedra sharing one apex vertex: each fan at the apex is closed.
  PolygonSoup soup = soup_of(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
      {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}, {0, 4, 5}, {0, 6, 4}, {4, 6, 5}, {0, 5, 6}});
  EXPECT_NE(build_error(soup).find("vertex 0"), std::string::npos);
  BuildResult r = build_mesh(soup);
  EXPECT_MESH_VALID(r.mesh);
  EXPECT_EQ(connected_components(r.mesh).count, 2u);
  EXPECT_EQ(euler_characteristic(r.mesh), 4);
}

TEST(Build, DegenerateFacesDroppedOrRejected) {
  PolygonSoup soup = soup_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 1, 1}});
  EXPECT_NE(build_error(soup).find("face 1 uses the same vertex twice"), std::string::npos);
  BuildResult r = build_mesh(soup);
  EXPECT_EQ(r.report.degenerate_faces, 1u);
  EXPECT_EQ(r.report.dropped_faces, std::vector<uint32_t>{1});
  EXPECT_EQ(r.mesh.n_faces(), 1u);
  EXPECT_EQ(r.face_origin, std::vector<uint32_t>{0});
  EXPECT_MESH_VALID(r.mesh);
}

TEST(Build, AttributesFollowVerticesAndCorners) {
  PolygonSoup soup = soup_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2, 3}});
  soup.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  soup.corner_texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  soup.vertex_scalars.push_back({"height", {0, 1, 2, 3}});
  soup.face_scalars.push_back({"quality", {0.5}});
  HalfedgeMesh m = build_mesh(soup).mesh;
  ASSERT_TRUE(m.has_vertex_property("v:normal"));
  ASSERT_TRUE(m.has_vertex_property("v:height"));
  ASSERT_TRUE(m.has_face_property("f:quality"));
  auto tex = m.get_halfedge_property<Vec2>("h:texcoord");
  ASSERT_TRUE(tex);
  for (HalfedgeId h : m.halfedges(FaceId(0))) {
    const Vec3 p = m.position(m.to_vertex(h));
    EXPECT_EQ(tex[h], Vec2(p.x(), p.y())) << "texcoord of the corner at to_vertex(h)";
  }
  PolygonSoup back = to_soup(m);
  EXPECT_EQ(back.corner_texcoords, soup.corner_texcoords);
  ASSERT_EQ(back.vertex_scalars.size(), 1u);
  EXPECT_EQ(back.vertex_scalars[0].values, soup.vertex_scalars[0].values);
  EXPECT_EQ(back.face_scalars[0].values, std::vector<double>{0.5});
}

TEST(Properties, AddGetRemoveAndCopySemantics) {
  HalfedgeMesh m = tetrahedron();
  auto w = m.add_vertex_property<double>("v:weight", 2.5);
  ASSERT_TRUE(w);
  EXPECT_EQ(w[VertexId(3)], 2.5);
  w[VertexId(1)] = 7;
  EXPECT_FALSE(m.add_vertex_property<double>("v:weight")) << "names are unique";
  EXPECT_FALSE(m.get_vertex_property<int>("v:weight")) << "types must match";
  HalfedgeMesh copy = m;
  auto wc = copy.get_vertex_property<double>("v:weight");
  wc[VertexId(1)] = -1;
  EXPECT_EQ(w[VertexId(1)], 7) << "a copy owns its own arrays";
  m.remove_vertex_property("v:weight");
  EXPECT_FALSE(m.has_vertex_property("v:weight"));
  EXPECT_TRUE(copy.has_vertex_property("v:weight"));
  EXPECT_THROW(m.remove_vertex_property("v:point"), Error);
  // The copy's connectivity is usable after the original is gone.
  HalfedgeMesh moved = std::move(copy);
  EXPECT_MESH_VALID(moved);
}

TEST(Circulators, IcosphereOneRings) {
  HalfedgeMesh m = make_icosphere(1.0, 2);
  size_t valence5 = 0;
  for (VertexId v : m.vertices()) {
    const size_t k = m.valence(v);
    EXPECT_TRUE(k == 5 || k == 6);
    valence5 += (k == 5);
    // Neighbours come counter-clockwise seen from outside: consecutive pairs make triangles
    // whose normal points away from the centre.
    std::vector<VertexId> ring;
    for (VertexId w : m.vertices(v)) ring.push_back(w);
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec3 a = m.position(ring[i]) - m.position(v);
      const Vec3 b = m.position(ring[(i + 1) % ring.size()]) - m.position(v);
      EXPECT_GT(a.cross(b).dot(m.position(v)), 0);
    }
    EXPECT_EQ(m.faces(v).size(), k);
  }
  EXPECT_EQ(valence5, 12u) << "an icosphere keeps the 12 icosahedron vertices of valence 5";
  for (FaceId f : m.faces()) {
    EXPECT_EQ(m.valence(f), 3u);
  }
}

TEST(Topology, ComponentsGenusAndBoundaries) {
  HalfedgeMesh torus = make_torus(1.0, 0.3, 24, 12);
  EXPECT_EQ(euler_characteristic(torus), 0);
  EXPECT_EQ(genus(torus), 1);
  HalfedgeMesh grid = make_grid(5, 4);
  EXPECT_EQ(boundary_loops(grid).size(), 1u);
  EXPECT_EQ(boundary_loops(grid)[0].size(), 18u);
  EXPECT_EQ(genus(grid), 0);
  // Two tori and a sphere in one mesh.
  PolygonSoup a = to_soup(torus), b = to_soup(make_icosphere(1.0, 1));
  const uint32_t offset = uint32_t(a.positions.size());
  for (size_t f = 0; f < b.num_faces(); ++f) {
    std::vector<uint32_t> face;
    for (uint32_t c = b.face_offsets[f]; c < b.face_offsets[f + 1]; ++c)
      face.push_back(b.face_vertices[c] + offset);
    a.add_face(face.begin(), face.end());
  }
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.positions.push_back({9, 9, 9});  // an isolated vertex
  HalfedgeMesh both = build_mesh(a).mesh;
  Components c = connected_components(both);
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.isolated_vertices, 1u);
  EXPECT_EQ(genus(both), 1);
}

TEST(Measures, CubeAndSphere) {
  HalfedgeMesh cube = make_cube(2.0, 4, true);
  EXPECT_NEAR(surface_area(cube), 24.0, 1e-12);
  EXPECT_NEAR(enclosed_volume(cube), 8.0, 1e-12);
  BoundingBox box = bounding_box(cube);
  EXPECT_EQ(box.min, Vec3(-1, -1, -1));
  EXPECT_EQ(box.max, Vec3(1, 1, 1));
  EXPECT_NEAR(box.diagonal(), std::sqrt(12.0), 1e-15);
  EdgeLengthStats e = edge_length_stats(cube);
  EXPECT_NEAR(e.min, 0.5, 1e-12);
  EXPECT_NEAR(e.max, 0.5, 1e-12);
  EXPECT_NEAR(e.stddev, 0.0, 1e-7);

  HalfedgeMesh sphere = make_icosphere(1.0, 5);
  // An inscribed polyhedron slightly underestimates area and volume; at 20k faces both are
  // within 0.2% (the chord error is about h^2/8 for edge length h ~ 0.02).
  EXPECT_NEAR(surface_area(sphere), 4 * M_PI, 4 * M_PI * 2e-3);
  EXPECT_NEAR(enclosed_volume(sphere), 4.0 / 3.0 * M_PI, 4.0 / 3.0 * M_PI * 2e-3);
  for (auto weighting : {NormalWeighting::Area, NormalWeighting::Angle}) {
    auto n = compute_vertex_normals(sphere, weighting);
    double worst = 0;
    for (VertexId v : sphere.vertices())
      worst = std::max(worst, std::acos(std::min(1.0, n[v].dot(sphere.position(v)))));
    // The error of averaged face normals is O(h); h ~ 0.02 here, so half of h is the bound.
    EXPECT_LT(worst, 0.01) << "vertex normals of a sphere are radial";
  }
}

TEST(Samples, AllSamplesBuildAndNameErrors) {
  for (const SampleInfo& info : list_samples()) {
    HalfedgeMesh m = make_sample(info.name);
    EXPECT_MESH_VALID(m);
    EXPECT_GT(m.n_vertices(), 0u) << info.name;
    EXPECT_EQ(m.n_faces() == 0, info.point_cloud) << info.name;
  }
  HalfedgeMesh bunny = make_bunny();
  EXPECT_EQ(bunny.n_vertices(), 1839u);
  EXPECT_EQ(bunny.n_faces(), 3674u);
  try {
    make_sample("teapot");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bunny"), std::string::npos);
  }
}

TEST(Samples, NoiseAndSamplingAreDeterministic) {
  HalfedgeMesh a = make_sample("noisy-sphere"), b = make_sample("noisy-sphere");
  EXPECT_EQ(a.positions(), b.positions());
  HalfedgeMesh s = make_icosphere(2.0, 3);
  HalfedgeMesh cloud = sample_surface(s, {5000, true, 3});
  EXPECT_EQ(cloud.n_vertices(), 5000u);
  for (VertexId v : cloud.vertices()) {
    EXPECT_LE(cloud.position(v).norm(), 2.0 + 1e-12);
  }
}

namespace {

// The mean difference of the two vertex indices over the edges: how far apart neighbours are
// in memory.
double mean_edge_span(const HalfedgeMesh& m) {
  double sum = 0;
  for (EdgeId e : m.edges())
    sum += std::abs(double(m.vertex(e, 0).idx()) - double(m.vertex(e, 1).idx()));
  return sum / double(m.n_edges());
}

std::pair<int, int> sorted_pair(int a, int b) {
  return {std::min(a, b), std::max(a, b)};
}

std::vector<uint32_t> shuffled(size_t n, Random& random) {
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i) order[i] = i;
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[random.below(i)]);
  return order;
}

}  // namespace

TEST(Locality, RenumberingKeepsTheMeshItsPropertiesAndBringsNeighboursTogether) {
  HalfedgeMesh m = make_icosphere(1.0, 5);
  Random random(7);
  m.reorder(shuffled(m.vertices_size(), random), shuffled(m.edges_size(), random),
            shuffled(m.faces_size(), random));
  // Holes, as local operations leave them.
  for (uint32_t i = 0, done = 0; done < 300; i += 37) {
    const HalfedgeId h = m.halfedge(EdgeId(i % uint32_t(m.edges_size())), 0);
    if (is_collapse_ok(m, h)) collapse(m, h), ++done;
  }
  ASSERT_TRUE(m.has_garbage());
  // Each element's identity as a property: the vertices' through renumbering must follow them.
  auto vid = m.vertex_property<int>("v:id", -1);
  auto eid = m.edge_property<int>("e:id", -1);
  auto fid = m.face_property<int>("f:id", -1);
  std::vector<Vec3> position;
  std::vector<std::pair<int, int>> edge_ends;
  std::vector<std::set<int>> face_corners;
  for (VertexId v : m.vertices()) vid[v] = int(position.size()), position.push_back(m.position(v));
  for (EdgeId e : m.edges()) {
    eid[e] = int(edge_ends.size());
    edge_ends.push_back(sorted_pair(vid[m.vertex(e, 0)], vid[m.vertex(e, 1)]));
  }
  for (FaceId f : m.faces()) {
    fid[f] = int(face_corners.size());
    std::set<int> corners;
    for (VertexId v : m.vertices(f)) corners.insert(vid[v]);
    face_corners.push_back(corners);
  }
  const double span_before = mean_edge_span(m);
  order_for_locality(m);

  EXPECT_FALSE(m.has_garbage());
  EXPECT_TRUE(check_validity(m).ok()) << check_validity(m).summary();
  ASSERT_EQ(m.n_vertices(), position.size());
  ASSERT_EQ(m.n_edges(), edge_ends.size());
  ASSERT_EQ(m.n_faces(), face_corners.size());
  for (VertexId v : m.vertices()) EXPECT_EQ(m.position(v), position[vid[v]]);
  for (EdgeId e : m.edges())
    EXPECT_EQ(sorted_pair(vid[m.vertex(e, 0)], vid[m.vertex(e, 1)]), edge_ends[eid[e]]);
  for (FaceId f : m.faces()) {
    std::set<int> corners;
    for (VertexId v : m.vertices(f)) corners.insert(vid[v]);
    EXPECT_EQ(corners, face_corners[fid[f]]);
  }
  // A shuffled mesh's neighbours are a third of the mesh apart; along the Morton curve, a
  // small fraction of that.
  const double span_after = mean_edge_span(m);
  EXPECT_LT(span_after, 0.1 * span_before) << span_before << " -> " << span_after;
  // Edges and faces follow their first vertex: the first face is at the first vertex.
  bool first_face_at_first_vertex = false;
  for (VertexId v : m.vertices(FaceId(0))) first_face_at_first_vertex |= v.idx() == 0;
  EXPECT_TRUE(first_face_at_first_vertex);
}

TEST(Locality, AnOrderThatIsNotOfTheLiveElementsIsRefusedAndLeavesTheMesh) {
  HalfedgeMesh m = make_icosphere(1.0, 2);
  const std::vector<Vec3> before = m.positions();
  std::vector<uint32_t> v(m.vertices_size()), e(m.edges_size()), f(m.faces_size());
  for (uint32_t i = 0; i < v.size(); ++i) v[i] = i;
  for (uint32_t i = 0; i < e.size(); ++i) e[i] = i;
  for (uint32_t i = 0; i < f.size(); ++i) f[i] = i;
  std::vector<uint32_t> twice = v;
  twice[1] = 0;
  EXPECT_THROW(m.reorder(twice, e, f), std::logic_error);
  std::vector<uint32_t> short_faces(f.begin(), f.end() - 1);
  EXPECT_THROW(m.reorder(v, e, short_faces), std::logic_error);
  EXPECT_EQ(m.positions(), before);
  EXPECT_TRUE(check_validity(m).ok());
}
