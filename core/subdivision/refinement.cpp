#include "core/subdivision/refinement.h"

#include <cmath>
#include <string>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"

namespace polylab {

namespace {
constexpr uint32_t kNone = UINT32_MAX;
}

std::vector<uint8_t> sharp_edges(const HalfedgeMesh& mesh, double crease_angle) {
  std::vector<uint8_t> sharp(mesh.edges_size(), 0);
  std::vector<Vec3> normals;
  if (crease_angle > 0) {
    normals.assign(mesh.faces_size(), Vec3::Zero());
    for (FaceId f : mesh.faces()) normals[f.idx()] = face_normal(mesh, f);
  }
  const double cos_limit = std::cos(crease_angle * M_PI / 180.0);
  for (EdgeId e : mesh.edges()) {
    if (mesh.is_boundary(e)) {
      sharp[e.idx()] = 1;
    } else if (crease_angle > 0) {
      const Vec3& a = normals[mesh.face(e, 0).idx()];
      const Vec3& b = normals[mesh.face(e, 1).idx()];
      sharp[e.idx()] = a.dot(b) < cos_limit;
    }
  }
  return sharp;
}

Vec3 crease_vertex_point(const HalfedgeMesh& mesh, VertexId v, const VertexClass& c) {
  return 0.75 * mesh.position(v) +
         0.125 * (mesh.position(c.crease_ends[0]) + mesh.position(c.crease_ends[1]));
}

std::vector<VertexClass> classify_vertices(const HalfedgeMesh& mesh,
                                           const std::vector<uint8_t>& sharp,
                                           SubdivisionBoundary boundary) {
  std::vector<VertexClass> classes(mesh.vertices_size());
  for (VertexId v : mesh.vertices()) {
    if (mesh.is_isolated(v)) continue;
    VertexClass& c = classes[v.idx()];
    const bool on_boundary = mesh.is_boundary(v);
    if (on_boundary && boundary == SubdivisionBoundary::Fixed) {
      c.rule = VertexRule::Corner;
      continue;
    }
    int count = 0, valence = 0, first = -1, second = -1;
    for (HalfedgeId h : mesh.halfedges(v)) {
      if (sharp[mesh.edge(h).idx()]) {
        if (count < 2) c.crease_ends[count] = mesh.to_vertex(h);
        (count == 0 ? first : second) = valence;
        ++count;
      }
      ++valence;
    }
    c.rule = count == 0   ? VertexRule::Smooth
             : count == 1 ? VertexRule::Dart
             : count == 2 ? VertexRule::Crease
                          : VertexRule::Corner;
    // A boundary vertex of a single face is the corner of a sheet: it stays, as the corner of
    // the boundary curve (else the sheet's corners would round off).
    if (on_boundary && valence == 2) c.rule = VertexRule::Corner;
    if (c.rule == VertexRule::Crease) {
      // Regular: the crease cuts the one-ring of a regular vertex into two regular halves.
      const size_t faces = mesh.faces(v).size();
      c.regular_crease = on_boundary ? faces == 3 : valence == 6 && second - first == 3;
    }
  }
  return classes;
}

void require_faces(const HalfedgeMesh& mesh, size_t face_size, const char* scheme) {
  if (mesh.n_faces() == 0)
    throw InputError(std::string(scheme) + " subdivides meshes; this model has no faces");
  if (face_size == 0) return;
  for (FaceId f : mesh.faces())
    if (mesh.valence(f) != face_size)
      throw InputError(std::string(scheme) + " needs a mesh of triangles; face " +
                       std::to_string(f.idx()) + " has " + std::to_string(mesh.valence(f)) +
                       " sides: run mesh.triangulate first");
}

HalfedgeMesh subdivide_levels(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                              double growth, Progress& progress, const SubdivisionLevel& level) {
  std::vector<uint8_t> sharp = sharp_edges(mesh, params.crease_angle);
  HalfedgeMesh current = mesh;
  ProgressStages stages(progress);
  const double total = std::pow(growth, params.levels) - 1;
  for (int i = 0; i < params.levels; ++i) {
    stages((std::pow(growth, i) - 1) / total, (std::pow(growth, i + 1) - 1) / total);
    current = level(current, sharp, params, progress);
  }
  return current;
}

Refinement::Refinement(const HalfedgeMesh& coarse, bool face_points)
    : coarse_(coarse), face_points_(face_points) {
  vertex_index_.assign(coarse.vertices_size(), kNone);
  for (VertexId v : coarse.vertices())
    if (!coarse.is_isolated(v)) vertex_index_[v.idx()] = n_vertices_++;
  edge_index_.assign(coarse.edges_size(), kNone);
  for (EdgeId e : coarse.edges()) edge_index_[e.idx()] = n_edges_++;
  face_index_.assign(coarse.faces_size(), kNone);
  for (FaceId f : coarse.faces()) face_index_[f.idx()] = n_faces_++;
  positions.assign(size(), Vec3::Zero());
}

uint32_t Refinement::corner_vertex(const Corner& c) const {
  switch (c.kind) {
    case Corner::AtVertex:
      return vertex(coarse_.to_vertex(c.h));
    case Corner::AtEdge:
      return edge_point(coarse_.edge(c.h));
    case Corner::AtFace:
      return face_point(coarse_.face(c.h));
  }
  return kNone;
}

void Refinement::add_face(std::initializer_list<Corner> corners) {
  for (const Corner& c : corners) {
    face_vertices_.push_back(corner_vertex(c));
    corners_.push_back(c);
  }
  face_offsets_.push_back(uint32_t(face_vertices_.size()));
}

void Refinement::split_triangles() {
  using C = Corner;
  for (FaceId f : coarse_.faces()) {
    const HalfedgeId h0 = coarse_.halfedge(f), h1 = coarse_.next(h0), h2 = coarse_.next(h1);
    // h_i points to corner i; the edge of h_i lies between corners i-1 and i.
    add_face({{C::AtVertex, h0}, {C::AtEdge, h1}, {C::AtEdge, h0}});
    add_face({{C::AtVertex, h1}, {C::AtEdge, h2}, {C::AtEdge, h1}});
    add_face({{C::AtVertex, h2}, {C::AtEdge, h0}, {C::AtEdge, h2}});
    add_face({{C::AtEdge, h0}, {C::AtEdge, h1}, {C::AtEdge, h2}});
  }
}

void Refinement::split_into_quads() {
  using C = Corner;
  for (FaceId f : coarse_.faces())
    for (HalfedgeId h : coarse_.halfedges(f)) {
      // The quad at the corner h points to: that vertex, the next edge's point, the face
      // point, this edge's point.
      add_face({{C::AtVertex, h}, {C::AtEdge, coarse_.next(h)}, {C::AtFace, h}, {C::AtEdge, h}});
    }
}

namespace {

// A vertex attribute carried linearly: a vertex keeps its value, an edge point gets its ends'
// mean, a face point its face's mean.
template <class T>
std::vector<T> refine_vertex_attribute(const HalfedgeMesh& coarse, const VertexProperty<T>& p,
                                       const Refinement& r, bool face_points) {
  std::vector<T> out(r.size(), T::Zero());
  for (VertexId v : coarse.vertices())
    if (!coarse.is_isolated(v)) out[r.vertex(v)] = p[v];
  for (EdgeId e : coarse.edges())
    out[r.edge_point(e)] = (p[coarse.vertex(e, 0)] + p[coarse.vertex(e, 1)]) / 2;
  if (face_points)
    for (FaceId f : coarse.faces()) {
      T sum = T::Zero();
      size_t n = 0;
      for (VertexId v : coarse.vertices(f)) sum += p[v], ++n;
      out[r.face_point(f)] = sum / float(n);
    }
  return out;
}

}  // namespace

HalfedgeMesh Refinement::build(std::vector<uint8_t>& sharp, Progress& progress) const {
  PolygonSoup soup;
  soup.positions = positions;
  soup.face_offsets = face_offsets_;
  soup.face_vertices = face_vertices_;
  if (const auto htex = coarse_.get_halfedge_property<Vec2>("h:texcoord")) {
    // Per corner, within its face: seams between charts stay where they were.
    soup.corner_texcoords.reserve(corners_.size());
    for (const Corner& c : corners_) {
      const HalfedgeId h = c.h;
      if (c.kind == Corner::AtVertex) {
        soup.corner_texcoords.push_back(htex[h]);
      } else if (c.kind == Corner::AtEdge) {
        soup.corner_texcoords.push_back((htex[coarse_.prev(h)] + htex[h]) / 2);
      } else {
        Vec2 sum = Vec2::Zero();
        double n = 0;
        for (HalfedgeId g : coarse_.halfedges(coarse_.face(h))) sum += htex[g], n += 1;
        soup.corner_texcoords.push_back(sum / n);
      }
    }
  }
  if (const auto p = coarse_.get_vertex_property<Vec2>("v:texcoord"))
    soup.texcoords = refine_vertex_attribute(coarse_, p, *this, face_points_);
  if (const auto p = coarse_.get_vertex_property<Eigen::Vector3f>("v:color"))
    soup.colors = refine_vertex_attribute(coarse_, p, *this, face_points_);
  progress.step(0.5, "building the refined mesh");

  BuildParams params;
  params.policy = NonManifoldPolicy::Reject;
  HalfedgeMesh fine = build_mesh(soup, params).mesh;
  // Normals a file brought describe the coarse surface: the refined one gets its own.
  if (coarse_.has_vertex_property("v:normal")) compute_vertex_normals(fine);

  std::vector<uint8_t> fine_sharp(fine.edges_size(), 0);
  for (EdgeId e : coarse_.edges()) {
    if (!sharp[e.idx()]) continue;
    const VertexId mid(edge_point(e));
    for (int i = 0; i < 2; ++i) {
      const EdgeId half = fine.find_edge(VertexId(vertex(coarse_.vertex(e, i))), mid);
      if (half.is_valid()) fine_sharp[half.idx()] = 1;
    }
  }
  sharp = std::move(fine_sharp);
  return fine;
}

}  // namespace polylab
