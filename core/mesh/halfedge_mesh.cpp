#include "core/mesh/halfedge_mesh.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"

namespace polylab {

namespace {
const char* const kBuiltinNames[] = {"v:connectivity", "h:connectivity", "f:connectivity",
                                     "v:point",        "v:deleted",      "e:deleted",
                                     "f:deleted"};
bool is_builtin(const std::string& name) {
  for (const char* n : kBuiltinNames)
    if (name == n) return true;
  return false;
}
}  // namespace

HalfedgeMesh::HalfedgeMesh() {
  vprops_.add<VertexConnectivity>("v:connectivity");
  hprops_.add<HalfedgeConnectivity>("h:connectivity");
  fprops_.add<FaceConnectivity>("f:connectivity");
  vprops_.add<Vec3>("v:point", Vec3::Zero());
  vprops_.add<uint8_t>("v:deleted", 0);
  eprops_.add<uint8_t>("e:deleted", 0);
  fprops_.add<uint8_t>("f:deleted", 0);
  bind_builtin_properties();
}

HalfedgeMesh::HalfedgeMesh(const HalfedgeMesh& other) {
  *this = other;
}

HalfedgeMesh& HalfedgeMesh::operator=(const HalfedgeMesh& other) {
  if (this == &other) return *this;
  vprops_ = other.vprops_;
  hprops_ = other.hprops_;
  eprops_ = other.eprops_;
  fprops_ = other.fprops_;
  deleted_vertices_ = other.deleted_vertices_;
  deleted_edges_ = other.deleted_edges_;
  deleted_faces_ = other.deleted_faces_;
  bind_builtin_properties();
  return *this;
}

void HalfedgeMesh::bind_builtin_properties() {
  vconn_ = VertexProperty<VertexConnectivity>(vprops_.get<VertexConnectivity>("v:connectivity"));
  hconn_ =
      HalfedgeProperty<HalfedgeConnectivity>(hprops_.get<HalfedgeConnectivity>("h:connectivity"));
  fconn_ = FaceProperty<FaceConnectivity>(fprops_.get<FaceConnectivity>("f:connectivity"));
  points_ = VertexProperty<Vec3>(vprops_.get<Vec3>("v:point"));
  vdeleted_ = VertexProperty<uint8_t>(vprops_.get<uint8_t>("v:deleted"));
  edeleted_ = EdgeProperty<uint8_t>(eprops_.get<uint8_t>("e:deleted"));
  fdeleted_ = FaceProperty<uint8_t>(fprops_.get<uint8_t>("f:deleted"));
}

void HalfedgeMesh::remove_user(PropertyContainer& c, const std::string& name) {
  if (is_builtin(name)) throw Error("property '" + name + "' is built in and cannot be removed");
  c.remove(name);
}

void HalfedgeMesh::copy_attributes(VertexId from, VertexId to) {
  vprops_.copy_element_if(from.idx(), to.idx(),
                          [](const std::string& n) { return !is_builtin(n); });
}
void HalfedgeMesh::copy_attributes(FaceId from, FaceId to) {
  fprops_.copy_element_if(from.idx(), to.idx(),
                          [](const std::string& n) { return !is_builtin(n); });
}
void HalfedgeMesh::copy_attributes(HalfedgeId from, HalfedgeId to) {
  hprops_.copy_element_if(from.idx(), to.idx(),
                          [](const std::string& n) { return !is_builtin(n); });
}
void HalfedgeMesh::copy_attributes(EdgeId from, EdgeId to) {
  eprops_.copy_element_if(from.idx(), to.idx(),
                          [](const std::string& n) { return !is_builtin(n); });
}

bool HalfedgeMesh::is_boundary(FaceId f) const {
  for (HalfedgeId h : halfedges(f))
    if (is_boundary(opposite(h))) return true;
  return false;
}

bool HalfedgeMesh::is_manifold(VertexId v) const {
  // A vertex is manifold when its outgoing halfedges contain at most one boundary halfedge:
  // more would mean several fans meet at v.
  int gaps = 0;
  for (HalfedgeId h : halfedges(v))
    if (is_boundary(h)) ++gaps;
  return gaps < 2;
}

size_t HalfedgeMesh::valence(FaceId f) const {
  size_t n = 0;
  for (HalfedgeId h : halfedges(f)) {
    (void)h;
    ++n;
  }
  return n;
}

bool HalfedgeMesh::is_triangle_mesh() const {
  for (FaceId f : faces())
    if (valence(f) != 3) return false;
  return true;
}

bool HalfedgeMesh::is_quad_mesh() const {
  for (FaceId f : faces())
    if (valence(f) != 4) return false;
  return true;
}

HalfedgeId HalfedgeMesh::find_halfedge(VertexId a, VertexId b) const {
  for (HalfedgeId h : halfedges(a))
    if (to_vertex(h) == b) return h;
  return HalfedgeId();
}

EdgeId HalfedgeMesh::find_edge(VertexId a, VertexId b) const {
  HalfedgeId h = find_halfedge(a, b);
  return h.is_valid() ? edge(h) : EdgeId();
}

std::vector<FaceId> HalfedgeMesh::faces(VertexId v) const {
  std::vector<FaceId> out;
  for (FaceId f : faces_with_gaps(v))
    if (f.is_valid()) out.push_back(f);
  return out;
}

VertexId HalfedgeMesh::new_vertex(const Vec3& p) {
  vprops_.push_back();
  VertexId v(uint32_t(vprops_.size() - 1));
  points_[v] = p;
  return v;
}

HalfedgeId HalfedgeMesh::new_edge(VertexId from, VertexId to) {
  eprops_.push_back();
  hprops_.push_back();
  hprops_.push_back();
  HalfedgeId h0(uint32_t(hprops_.size() - 2));
  HalfedgeId h1(uint32_t(hprops_.size() - 1));
  set_to_vertex(h0, to);
  set_to_vertex(h1, from);
  return h0;
}

FaceId HalfedgeMesh::new_face() {
  fprops_.push_back();
  return FaceId(uint32_t(fprops_.size() - 1));
}

void HalfedgeMesh::reserve(size_t vertices, size_t edges, size_t faces) {
  vprops_.reserve(vertices);
  hprops_.reserve(2 * edges);
  eprops_.reserve(edges);
  fprops_.reserve(faces);
}

void HalfedgeMesh::resize_for_build(size_t vertices, size_t edges, size_t faces) {
  vprops_.resize(vertices);
  hprops_.resize(2 * edges);
  eprops_.resize(edges);
  fprops_.resize(faces);
}

void HalfedgeMesh::adjust_outgoing_halfedge(VertexId v) {
  HalfedgeId start = halfedge(v);
  if (!start.is_valid()) return;
  HalfedgeId h = start;
  do {
    if (is_boundary(h)) {
      set_halfedge(v, h);
      return;
    }
    h = ccw_rotated(h);
  } while (h != start);
}

void HalfedgeMesh::mark_deleted(VertexId v) {
  if (vdeleted_[v]) return;
  vdeleted_[v] = 1;
  ++deleted_vertices_;
}

void HalfedgeMesh::mark_deleted(EdgeId e) {
  if (edeleted_[e]) return;
  edeleted_[e] = 1;
  ++deleted_edges_;
}

void HalfedgeMesh::mark_deleted(FaceId f) {
  if (fdeleted_[f]) return;
  fdeleted_[f] = 1;
  ++deleted_faces_;
}

void HalfedgeMesh::delete_face(FaceId f) {
  if (is_deleted(f)) return;
  // After the PMP library's delete_face: make the face a boundary loop, then remove edges that
  // now have no face on either side, then relink the boundary around affected vertices.
  std::vector<HalfedgeId> loop;
  for (HalfedgeId h : halfedges(f)) loop.push_back(h);
  std::vector<EdgeId> dead_edges;
  std::vector<VertexId> touched;
  for (HalfedgeId h : loop) {
    set_face(h, FaceId());
    if (is_boundary(opposite(h))) dead_edges.push_back(edge(h));
    touched.push_back(to_vertex(h));
  }
  mark_deleted(f);
  for (EdgeId e : dead_edges) {
    HalfedgeId h0 = halfedge(e, 0), h1 = halfedge(e, 1);
    VertexId v0 = to_vertex(h0), v1 = to_vertex(h1);
    HalfedgeId next0 = next(h0), prev0 = prev(h0);
    HalfedgeId next1 = next(h1), prev1 = prev(h1);
    // Unlink h0 and h1 from their loops.
    set_next(prev0, next1);
    set_next(prev1, next0);
    // Vertices pointing at a removed halfedge take the next one around, or become isolated.
    if (halfedge(v0) == h1) set_halfedge(v0, next0 == h1 ? HalfedgeId() : next0);
    if (halfedge(v1) == h0) set_halfedge(v1, next1 == h0 ? HalfedgeId() : next1);
    mark_deleted(e);
  }
  for (VertexId v : touched) {
    HalfedgeId h = halfedge(v);
    if (h.is_valid() && is_deleted(h)) h = HalfedgeId();
    set_halfedge(v, h);
    if (!h.is_valid()) {
      mark_deleted(v);
    } else {
      adjust_outgoing_halfedge(v);
    }
  }
}

void HalfedgeMesh::delete_vertex(VertexId v) {
  if (is_deleted(v)) return;
  std::vector<FaceId> incident = faces(v);
  for (FaceId f : incident) delete_face(f);
  mark_deleted(v);
}

void HalfedgeMesh::relabel_halfedges(const std::vector<uint32_t>& old_of_new) {
  std::vector<uint32_t> new_of_old(old_of_new.size()), edge_old_of_new(old_of_new.size() / 2);
  for (uint32_t h = 0; h < old_of_new.size(); ++h) new_of_old[old_of_new[h]] = h;
  for (uint32_t e = 0; e < edge_old_of_new.size(); ++e) edge_old_of_new[e] = old_of_new[2 * e] >> 1;
  hprops_.compact(old_of_new);
  eprops_.compact(edge_old_of_new);
  auto map_h = [&](HalfedgeId h) { return h.is_valid() ? HalfedgeId(new_of_old[h.idx()]) : h; };
  for (auto& c : vconn_.vector()) c.halfedge = map_h(c.halfedge);
  for (auto& c : fconn_.vector()) c.halfedge = map_h(c.halfedge);
  for (auto& c : hconn_.vector()) {
    c.next = map_h(c.next);
    c.prev = map_h(c.prev);
  }
}

void HalfedgeMesh::garbage_collection() {
  if (!has_garbage()) return;
  std::vector<uint32_t> vkeep, ekeep, fkeep;
  for (VertexId v : vertices()) vkeep.push_back(v.idx());
  for (EdgeId e : edges()) ekeep.push_back(e.idx());
  for (FaceId f : faces()) fkeep.push_back(f.idx());
  renumber(vkeep, ekeep, fkeep);
}

void HalfedgeMesh::reorder(const std::vector<uint32_t>& vertex_order,
                           const std::vector<uint32_t>& edge_order,
                           const std::vector<uint32_t>& face_order) {
  // Each list must hold every live element once: anything else would leave dangling handles.
  auto check = [](const std::vector<uint32_t>& order, size_t size, size_t live,
                  const std::vector<uint8_t>& deleted) {
    std::vector<uint8_t> seen(size, 0);
    bool ok = order.size() == live;
    for (uint32_t i : order) {
      ok = ok && i < size && !deleted[i] && !seen[i];
      if (ok) seen[i] = 1;
    }
    if (!ok) throw std::logic_error("reorder: an order is not one of the live elements");
  };
  check(vertex_order, vertices_size(), n_vertices(), vdeleted_.vector());
  check(edge_order, edges_size(), n_edges(), edeleted_.vector());
  check(face_order, faces_size(), n_faces(), fdeleted_.vector());
  renumber(vertex_order, edge_order, face_order);
}

void HalfedgeMesh::renumber(const std::vector<uint32_t>& vkeep, const std::vector<uint32_t>& ekeep,
                            const std::vector<uint32_t>& fkeep) {
  std::vector<uint32_t> vmap(vertices_size(), Handle<VertexTag>::kInvalid),
      emap(edges_size(), UINT32_MAX), fmap(faces_size(), UINT32_MAX), hkeep;
  for (uint32_t i = 0; i < vkeep.size(); ++i) vmap[vkeep[i]] = i;
  hkeep.reserve(2 * ekeep.size());
  for (uint32_t i = 0; i < ekeep.size(); ++i) {
    emap[ekeep[i]] = i;
    hkeep.push_back(2 * ekeep[i]);
    hkeep.push_back(2 * ekeep[i] + 1);
  }
  for (uint32_t i = 0; i < fkeep.size(); ++i) fmap[fkeep[i]] = i;
  auto map_h = [&](HalfedgeId h) {
    if (!h.is_valid()) return h;
    uint32_t e = emap[h.idx() >> 1];
    return e == UINT32_MAX ? HalfedgeId() : HalfedgeId((e << 1) | (h.idx() & 1u));
  };
  auto map_v = [&](VertexId v) { return v.is_valid() ? VertexId(vmap[v.idx()]) : v; };
  auto map_f = [&](FaceId f) { return f.is_valid() ? FaceId(fmap[f.idx()]) : f; };

  vprops_.compact(vkeep);
  hprops_.compact(hkeep);
  eprops_.compact(ekeep);
  fprops_.compact(fkeep);
  for (auto& c : vconn_.vector()) c.halfedge = map_h(c.halfedge);
  for (auto& c : hconn_.vector()) {
    c.to_vertex = map_v(c.to_vertex);
    c.next = map_h(c.next);
    c.prev = map_h(c.prev);
    c.face = map_f(c.face);
  }
  for (auto& c : fconn_.vector()) c.halfedge = map_h(c.halfedge);
  deleted_vertices_ = deleted_edges_ = deleted_faces_ = 0;
}

void HalfedgeMesh::clear() {
  *this = HalfedgeMesh();
}

}  // namespace polylab
