#include "core/io/snapshot.h"

#include <cstdint>
#include <cstring>

namespace polylab {

namespace {

constexpr char kMagic[8] = {'P', 'L', 'S', 'N', 'A', 'P', '0', '1'};

class Writer {
 public:
  template <class T>
  void value(const T& v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value(uint64_t(v.size()));
    const auto* p = reinterpret_cast<const uint8_t*>(v.data());
    out.insert(out.end(), p, p + v.size() * sizeof(T));
  }
  void text(const std::string& s) {
    value(uint64_t(s.size()));
    out.insert(out.end(), s.begin(), s.end());
  }
  std::vector<uint8_t> out;
};

class Reader {
 public:
  explicit Reader(ByteView bytes) : cursor_(bytes, 0, "snapshot") {}
  template <class T>
  T value() {
    return cursor_.read<T>("a snapshot field");
  }
  template <class T>
  std::vector<T> array() {
    const uint64_t n = value<uint64_t>();
    if (n > cursor_.remaining() / sizeof(T))
      throw IoError("snapshot: an array is longer than the data");
    std::vector<T> v(static_cast<size_t>(n));
    if (n > 0)  // an empty vector's data() may be null, which memcpy must not be given
      std::memcpy(static_cast<void*>(v.data()), cursor_.here(), size_t(n) * sizeof(T));
    cursor_.skip(size_t(n) * sizeof(T), "an array");
    return v;
  }
  std::string text() {
    const std::vector<char> c = array<char>();
    return std::string(c.begin(), c.end());
  }
  BinaryCursor& cursor() { return cursor_; }

 private:
  BinaryCursor cursor_;
};

// Gives a mesh built from the snapshot's polygons the halfedge numbering of the mesh it was
// written from. Building numbers edges in the order the faces first meet them, which is not the
// order an operation (a subdivision, a remesh) left them in, and operations that visit edges in
// order (remeshing, simplification's ties) would then give a restored model other results than
// the model itself. The stored numbering is checked against the built mesh: each face's loop
// must be the same cycle of vertices, pairs must stay pairs, anchors must be valid. Returns
// false, leaving the mesh unchanged, when it is not (the mesh then keeps the built numbering).
bool restore_numbering(HalfedgeMesh& mesh, const std::vector<uint32_t>& to_vertex,
                       const std::vector<uint32_t>& next,
                       const std::vector<uint32_t>& vertex_anchor,
                       const std::vector<uint32_t>& face_anchor) {
  const size_t nh = mesh.halfedges_size();
  if (mesh.has_garbage() || to_vertex.size() != nh || next.size() != nh ||
      vertex_anchor.size() != mesh.vertices_size() || face_anchor.size() != mesh.faces_size())
    return false;
  constexpr uint32_t kUnset = UINT32_MAX;
  std::vector<uint32_t> built_of_stored(nh, kUnset);
  for (FaceId f : mesh.faces()) {
    // Walk the face in both numberings in step, from the stored anchor's corner.
    uint32_t stored = face_anchor[f.idx()];
    if (stored >= nh) return false;
    const HalfedgeId first = mesh.halfedge(f);
    HalfedgeId built = first;
    while (mesh.to_vertex(built).idx() != to_vertex[stored]) {
      built = mesh.next(built);
      if (built == first) return false;  // the anchor's vertex is not in this face
    }
    const HalfedgeId start = built;
    do {
      if (stored >= nh || built_of_stored[stored] != kUnset ||
          to_vertex[stored] != mesh.to_vertex(built).idx())
        return false;
      built_of_stored[stored] = built.idx();
      stored = next[stored];
      built = mesh.next(built);
    } while (built != start);
    if (stored != face_anchor[f.idx()]) return false;  // the stored loop is longer
  }
  // Boundary halfedges are their pair's; every pair must stay a pair, and nothing taken twice.
  std::vector<uint8_t> taken(nh, 0);
  for (uint32_t h = 0; h < nh; ++h) {
    if (built_of_stored[h] == kUnset) {
      if (built_of_stored[h ^ 1] == kUnset) return false;
      built_of_stored[h] = built_of_stored[h ^ 1] ^ 1;
      if (mesh.face(HalfedgeId(built_of_stored[h])).is_valid()) return false;
    }
  }
  for (uint32_t h = 0; h < nh; ++h) {
    if (built_of_stored[h ^ 1] != (built_of_stored[h] ^ 1) || taken[built_of_stored[h]])
      return false;
    taken[built_of_stored[h]] = 1;
  }
  // A vertex's anchor leaves it (and is its boundary halfedge when it has one, as built).
  for (VertexId v : mesh.vertices()) {
    const uint32_t a = vertex_anchor[v.idx()];
    if (a == HalfedgeId().idx() && !mesh.halfedge(v).is_valid()) continue;  // isolated
    if (a >= nh) return false;
    const HalfedgeId anchor(built_of_stored[a]), built = mesh.halfedge(v);
    if (mesh.to_vertex(mesh.opposite(anchor)) != v ||
        mesh.face(anchor).is_valid() != mesh.face(built).is_valid())
      return false;
  }
  mesh.relabel_halfedges(built_of_stored);
  for (FaceId f : mesh.faces()) mesh.set_halfedge(f, HalfedgeId(face_anchor[f.idx()]));
  for (VertexId v : mesh.vertices())
    if (mesh.halfedge(v).is_valid()) mesh.set_halfedge(v, HalfedgeId(vertex_anchor[v.idx()]));
  return true;
}

}  // namespace

std::vector<uint8_t> write_snapshot(const HalfedgeMesh& mesh, const BuildReport& repairs) {
  const PolygonSoup soup = to_soup(mesh);
  Writer w;
  w.out.insert(w.out.end(), kMagic, kMagic + 8);
  w.array(soup.positions);
  w.array(soup.face_offsets);
  w.array(soup.face_vertices);
  w.array(soup.normals);
  w.array(soup.colors);
  w.array(soup.texcoords);
  w.array(soup.corner_texcoords);
  for (const auto* fields : {&soup.vertex_scalars, &soup.face_scalars}) {
    w.value(uint64_t(fields->size()));
    for (const ScalarField& f : *fields) {
      w.text(f.name);
      w.array(f.values);
    }
  }
  for (size_t v : {repairs.non_manifold_edges, repairs.inconsistent_edges,
                   repairs.non_manifold_vertices, repairs.added_vertices, repairs.degenerate_faces})
    w.value(uint64_t(v));
  // The halfedges' numbering (see restore_numbering). Ids are the soup's only without garbage.
  if (!mesh.has_garbage()) {
    std::vector<uint32_t> to_vertex, next, vertex_anchor, face_anchor;
    to_vertex.reserve(mesh.halfedges_size());
    next.reserve(mesh.halfedges_size());
    vertex_anchor.reserve(mesh.vertices_size());
    face_anchor.reserve(mesh.faces_size());
    for (const auto& c : mesh.halfedge_connectivity()) {
      to_vertex.push_back(c.to_vertex.idx());
      next.push_back(c.next.idx());
    }
    for (VertexId v : mesh.vertices()) vertex_anchor.push_back(mesh.halfedge(v).idx());
    for (FaceId f : mesh.faces()) face_anchor.push_back(mesh.halfedge(f).idx());
    w.array(to_vertex);
    w.array(next);
    w.array(vertex_anchor);
    w.array(face_anchor);
  }
  return std::move(w.out);
}

BuildResult read_snapshot(ByteView bytes) {
  if (bytes.size < 8 || std::memcmp(bytes.data, kMagic, 8) != 0)
    throw IoError("not a Polylab snapshot");
  Reader r(ByteView(bytes.data + 8, bytes.size - 8));
  PolygonSoup soup;
  soup.positions = r.array<Eigen::Vector3d>();
  soup.face_offsets = r.array<uint32_t>();
  soup.face_vertices = r.array<uint32_t>();
  soup.normals = r.array<Eigen::Vector3d>();
  soup.colors = r.array<Eigen::Vector3f>();
  soup.texcoords = r.array<Eigen::Vector2d>();
  soup.corner_texcoords = r.array<Eigen::Vector2d>();
  for (auto* fields : {&soup.vertex_scalars, &soup.face_scalars}) {
    const uint64_t n = r.value<uint64_t>();
    if (n > 10000) throw IoError("snapshot: too many scalar fields");
    for (uint64_t i = 0; i < n; ++i) {
      ScalarField f;
      f.name = r.text();
      f.values = r.array<double>();
      fields->push_back(std::move(f));
    }
  }
  BuildReport repairs;
  repairs.non_manifold_edges = size_t(r.value<uint64_t>());
  repairs.inconsistent_edges = size_t(r.value<uint64_t>());
  repairs.non_manifold_vertices = size_t(r.value<uint64_t>());
  repairs.added_vertices = size_t(r.value<uint64_t>());
  repairs.degenerate_faces = size_t(r.value<uint64_t>());
  BuildResult result = build_mesh(soup);  // validates every index and array length
  result.report = repairs;
  if (r.cursor().remaining() > 0) {
    const auto to_vertex = r.array<uint32_t>(), next = r.array<uint32_t>();
    const auto vertex_anchor = r.array<uint32_t>(), face_anchor = r.array<uint32_t>();
    restore_numbering(result.mesh, to_vertex, next, vertex_anchor, face_anchor);
  }
  return result;
}

}  // namespace polylab
