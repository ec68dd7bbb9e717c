// An index-based halfedge mesh for triangle, quad and general polygon meshes (and, with no
// faces, point clouds). Connectivity follows the PMP library: halfedges come in pairs,
// opposite(h) = h ^ 1 and edge(h) = h >> 1; a boundary halfedge has no face; a boundary
// vertex stores its outgoing boundary halfedge, so is_boundary(v) is O(1). Elements are
// deleted by marking; garbage_collection() compacts all property arrays.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/mesh/handles.h"
#include "core/mesh/properties.h"

namespace polylab {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

template <class H, class T>
using MeshProperty = Property<H, T>;
template <class T>
using VertexProperty = Property<VertexId, T>;
template <class T>
using HalfedgeProperty = Property<HalfedgeId, T>;
template <class T>
using EdgeProperty = Property<EdgeId, T>;
template <class T>
using FaceProperty = Property<FaceId, T>;

class HalfedgeMesh;

/// Iterates the live (not deleted) elements of one kind.
template <class H>
class ElementIterator {
 public:
  ElementIterator(const HalfedgeMesh* mesh, uint32_t index, uint32_t end)
      : mesh_(mesh), index_(index), end_(end) {
    skip_deleted();
  }
  H operator*() const { return H(index_); }
  ElementIterator& operator++() {
    ++index_;
    skip_deleted();
    return *this;
  }
  bool operator!=(const ElementIterator& o) const { return index_ != o.index_; }
  bool operator==(const ElementIterator& o) const { return index_ == o.index_; }

 private:
  inline void skip_deleted();
  const HalfedgeMesh* mesh_;
  uint32_t index_, end_;
};

template <class H>
class ElementRange {
 public:
  ElementRange(const HalfedgeMesh* mesh, uint32_t size) : mesh_(mesh), size_(size) {}
  ElementIterator<H> begin() const { return ElementIterator<H>(mesh_, 0, size_); }
  ElementIterator<H> end() const { return ElementIterator<H>(mesh_, size_, size_); }

 private:
  const HalfedgeMesh* mesh_;
  uint32_t size_;
};

/// Circulates halfedges by a step function until it returns to the start. Value maps the
/// current halfedge to what the range yields (the halfedge, its vertex, its face, ...).
template <class Step, class Value>
class HalfedgeCirculator {
 public:
  using value_type = decltype(Value()(std::declval<const HalfedgeMesh&>(), HalfedgeId()));
  HalfedgeCirculator(const HalfedgeMesh* mesh, HalfedgeId start, bool at_end)
      : mesh_(mesh), start_(start), current_(start), active_(at_end) {}
  value_type operator*() const { return Value()(*mesh_, current_); }
  HalfedgeCirculator& operator++() {
    current_ = Step()(*mesh_, current_);
    active_ = true;
    return *this;
  }
  bool operator!=(const HalfedgeCirculator& o) const {
    return current_ != o.current_ || active_ != o.active_;
  }

 private:
  const HalfedgeMesh* mesh_;
  HalfedgeId start_, current_;
  bool active_;
};

template <class Step, class Value>
class CirculatorRange {
 public:
  CirculatorRange(const HalfedgeMesh* mesh, HalfedgeId start) : mesh_(mesh), start_(start) {}
  HalfedgeCirculator<Step, Value> begin() const {
    // An invalid start (isolated vertex) gives an empty range: begin == end.
    return HalfedgeCirculator<Step, Value>(mesh_, start_, !start_.is_valid());
  }
  HalfedgeCirculator<Step, Value> end() const {
    return HalfedgeCirculator<Step, Value>(mesh_, start_, true);
  }

 private:
  const HalfedgeMesh* mesh_;
  HalfedgeId start_;
};

struct RotateCcw {
  inline HalfedgeId operator()(const HalfedgeMesh& m, HalfedgeId h) const;
};
struct NextInFace {
  inline HalfedgeId operator()(const HalfedgeMesh& m, HalfedgeId h) const;
};
struct AsHalfedge {
  HalfedgeId operator()(const HalfedgeMesh&, HalfedgeId h) const { return h; }
};
struct ToVertexOf {
  inline VertexId operator()(const HalfedgeMesh& m, HalfedgeId h) const;
};
struct FaceOf {
  inline FaceId operator()(const HalfedgeMesh& m, HalfedgeId h) const;
};
struct EdgeOf {
  inline EdgeId operator()(const HalfedgeMesh& m, HalfedgeId h) const;
};

class HalfedgeMesh {
 public:
  struct VertexConnectivity {
    HalfedgeId halfedge;  // outgoing; the boundary one if the vertex is on the boundary
  };
  struct HalfedgeConnectivity {
    VertexId to_vertex;
    HalfedgeId next, prev;
    FaceId face;  // invalid on the boundary
  };
  struct FaceConnectivity {
    HalfedgeId halfedge;
  };

  HalfedgeMesh();
  HalfedgeMesh(const HalfedgeMesh& other);
  HalfedgeMesh& operator=(const HalfedgeMesh& other);
  HalfedgeMesh(HalfedgeMesh&&) = default;
  HalfedgeMesh& operator=(HalfedgeMesh&&) = default;

  // --- sizes. *_size() counts deleted elements too; n_*() only live ones.
  size_t vertices_size() const { return vprops_.size(); }
  size_t halfedges_size() const { return hprops_.size(); }
  size_t edges_size() const { return eprops_.size(); }
  size_t faces_size() const { return fprops_.size(); }
  size_t n_vertices() const { return vprops_.size() - deleted_vertices_; }
  size_t n_halfedges() const { return 2 * n_edges(); }
  size_t n_edges() const { return eprops_.size() - deleted_edges_; }
  size_t n_faces() const { return fprops_.size() - deleted_faces_; }
  bool is_empty() const { return n_vertices() == 0; }
  bool has_garbage() const { return deleted_vertices_ + deleted_edges_ + deleted_faces_ > 0; }

  // --- element ranges over live elements
  ElementRange<VertexId> vertices() const { return {this, uint32_t(vertices_size())}; }
  ElementRange<HalfedgeId> halfedges() const { return {this, uint32_t(halfedges_size())}; }
  ElementRange<EdgeId> edges() const { return {this, uint32_t(edges_size())}; }
  ElementRange<FaceId> faces() const { return {this, uint32_t(faces_size())}; }

  // --- connectivity
  HalfedgeId halfedge(VertexId v) const { return vconn_[v].halfedge; }
  HalfedgeId halfedge(FaceId f) const { return fconn_[f].halfedge; }
  HalfedgeId halfedge(EdgeId e, int i) const { return HalfedgeId((e.idx() << 1) + uint32_t(i)); }
  VertexId to_vertex(HalfedgeId h) const { return hconn_[h].to_vertex; }
  VertexId from_vertex(HalfedgeId h) const { return to_vertex(opposite(h)); }
  VertexId vertex(EdgeId e, int i) const { return to_vertex(halfedge(e, i)); }
  HalfedgeId next(HalfedgeId h) const { return hconn_[h].next; }
  HalfedgeId prev(HalfedgeId h) const { return hconn_[h].prev; }
  HalfedgeId opposite(HalfedgeId h) const { return HalfedgeId(h.idx() ^ 1u); }
  EdgeId edge(HalfedgeId h) const { return EdgeId(h.idx() >> 1); }
  FaceId face(HalfedgeId h) const { return hconn_[h].face; }
  FaceId face(EdgeId e, int i) const { return face(halfedge(e, i)); }
  /// Rotates an outgoing halfedge counter-clockwise around its from-vertex.
  HalfedgeId ccw_rotated(HalfedgeId h) const { return opposite(prev(h)); }
  /// Rotates an outgoing halfedge clockwise around its from-vertex.
  HalfedgeId cw_rotated(HalfedgeId h) const { return next(opposite(h)); }

  bool is_boundary(HalfedgeId h) const { return !face(h).is_valid(); }
  bool is_boundary(EdgeId e) const {
    return is_boundary(halfedge(e, 0)) || is_boundary(halfedge(e, 1));
  }
  bool is_boundary(VertexId v) const {
    HalfedgeId h = halfedge(v);
    return !(h.is_valid() && face(h).is_valid());
  }
  /// True if any edge of f is on the boundary.
  bool is_boundary(FaceId f) const;
  bool is_isolated(VertexId v) const { return !halfedge(v).is_valid(); }
  /// True if the vertex has a single fan of faces (always, in a mesh built by build_mesh).
  bool is_manifold(VertexId v) const;

  size_t valence(VertexId v) const;
  size_t valence(FaceId f) const;
  bool is_triangle_mesh() const;
  bool is_quad_mesh() const;
  /// The halfedge from a to b, or invalid.
  HalfedgeId find_halfedge(VertexId a, VertexId b) const;
  EdgeId find_edge(VertexId a, VertexId b) const;

  // --- circulators
  using HalfedgesAroundVertex = CirculatorRange<RotateCcw, AsHalfedge>;
  using VerticesAroundVertex = CirculatorRange<RotateCcw, ToVertexOf>;
  using FacesAroundVertexRaw = CirculatorRange<RotateCcw, FaceOf>;
  using EdgesAroundVertex = CirculatorRange<RotateCcw, EdgeOf>;
  using HalfedgesAroundFace = CirculatorRange<NextInFace, AsHalfedge>;
  using VerticesAroundFace = CirculatorRange<NextInFace, ToVertexOf>;

  /// Outgoing halfedges of v, counter-clockwise.
  HalfedgesAroundVertex halfedges(VertexId v) const { return {this, halfedge(v)}; }
  /// The one-ring of v, counter-clockwise.
  VerticesAroundVertex vertices(VertexId v) const { return {this, halfedge(v)}; }
  EdgesAroundVertex edges(VertexId v) const { return {this, halfedge(v)}; }
  /// Faces around v; yields an invalid FaceId for the boundary gap: skip it with is_valid().
  FacesAroundVertexRaw faces_with_gaps(VertexId v) const { return {this, halfedge(v)}; }
  /// Faces around v (without the boundary gap).
  std::vector<FaceId> faces(VertexId v) const;
  HalfedgesAroundFace halfedges(FaceId f) const { return {this, halfedge(f)}; }
  VerticesAroundFace vertices(FaceId f) const { return {this, halfedge(f)}; }
  /// Halfedges of the loop that h belongs to (a face loop or a boundary loop).
  HalfedgesAroundFace loop(HalfedgeId h) const { return {this, h}; }

  // --- geometry
  Vec3& position(VertexId v) { return points_[v]; }
  const Vec3& position(VertexId v) const { return points_[v]; }
  std::vector<Vec3>& positions() { return points_.vector(); }
  const std::vector<Vec3>& positions() const { return points_.vector(); }

  // --- properties. Names use the PMP convention "v:name", "h:name", "e:name", "f:name".
  template <class T>
  VertexProperty<T> add_vertex_property(const std::string& name, T def = zero_value<T>()) {
    return VertexProperty<T>(vprops_.add<T>(name, def));
  }
  template <class T>
  VertexProperty<T> get_vertex_property(const std::string& name) const {
    return VertexProperty<T>(vprops_.get<T>(name));
  }
  template <class T>
  VertexProperty<T> vertex_property(const std::string& name, T def = zero_value<T>()) {
    auto p = get_vertex_property<T>(name);
    return p ? p : add_vertex_property<T>(name, def);
  }
  template <class T>
  HalfedgeProperty<T> add_halfedge_property(const std::string& name, T def = zero_value<T>()) {
    return HalfedgeProperty<T>(hprops_.add<T>(name, def));
  }
  template <class T>
  HalfedgeProperty<T> get_halfedge_property(const std::string& name) const {
    return HalfedgeProperty<T>(hprops_.get<T>(name));
  }
  template <class T>
  HalfedgeProperty<T> halfedge_property(const std::string& name, T def = zero_value<T>()) {
    auto p = get_halfedge_property<T>(name);
    return p ? p : add_halfedge_property<T>(name, def);
  }
  template <class T>
  EdgeProperty<T> add_edge_property(const std::string& name, T def = zero_value<T>()) {
    return EdgeProperty<T>(eprops_.add<T>(name, def));
  }
  template <class T>
  EdgeProperty<T> get_edge_property(const std::string& name) const {
    return EdgeProperty<T>(eprops_.get<T>(name));
  }
  template <class T>
  EdgeProperty<T> edge_property(const std::string& name, T def = zero_value<T>()) {
    auto p = get_edge_property<T>(name);
    return p ? p : add_edge_property<T>(name, def);
  }
  template <class T>
  FaceProperty<T> add_face_property(const std::string& name, T def = zero_value<T>()) {
    return FaceProperty<T>(fprops_.add<T>(name, def));
  }
  template <class T>
  FaceProperty<T> get_face_property(const std::string& name) const {
    return FaceProperty<T>(fprops_.get<T>(name));
  }
  template <class T>
  FaceProperty<T> face_property(const std::string& name, T def = zero_value<T>()) {
    auto p = get_face_property<T>(name);
    return p ? p : add_face_property<T>(name, def);
  }
  bool has_vertex_property(const std::string& name) const { return vprops_.exists(name); }
  bool has_halfedge_property(const std::string& name) const { return hprops_.exists(name); }
  bool has_edge_property(const std::string& name) const { return eprops_.exists(name); }
  bool has_face_property(const std::string& name) const { return fprops_.exists(name); }
  void remove_vertex_property(const std::string& name) { remove_user(vprops_, name); }
  void remove_halfedge_property(const std::string& name) { remove_user(hprops_, name); }
  void remove_edge_property(const std::string& name) { remove_user(eprops_, name); }
  void remove_face_property(const std::string& name) { remove_user(fprops_, name); }
  std::vector<std::string> vertex_property_names() const { return vprops_.names(); }
  std::vector<std::string> halfedge_property_names() const { return hprops_.names(); }
  std::vector<std::string> edge_property_names() const { return eprops_.names(); }
  std::vector<std::string> face_property_names() const { return fprops_.names(); }

  // --- low-level construction, used by the builder and the local operators. They keep the
  // property arrays in step but leave connectivity to the caller.
  VertexId new_vertex(const Vec3& p);
  /// Adds an edge; returns its first halfedge, which points to `to` (the second points to `from`).
  HalfedgeId new_edge(VertexId from, VertexId to);
  FaceId new_face();
  void reserve(size_t vertices, size_t edges, size_t faces);
  void set_halfedge(VertexId v, HalfedgeId h) { vconn_[v].halfedge = h; }
  void set_halfedge(FaceId f, HalfedgeId h) { fconn_[f].halfedge = h; }
  void set_to_vertex(HalfedgeId h, VertexId v) { hconn_[h].to_vertex = v; }
  void set_face(HalfedgeId h, FaceId f) { hconn_[h].face = f; }
  /// Links h -> n (sets next(h) and prev(n)).
  void set_next(HalfedgeId h, HalfedgeId n) {
    hconn_[h].next = n;
    hconn_[n].prev = h;
  }
  /// Makes the vertex's stored halfedge the boundary one if it has one (restores the invariant
  /// after a local change around v).
  void adjust_outgoing_halfedge(VertexId v);

  /// Copies the user properties (everything but connectivity, position and deletion marks) of
  /// one element to another: new elements made by an operator inherit their source's attributes.
  void copy_attributes(VertexId from, VertexId to);
  void copy_attributes(FaceId from, FaceId to);
  void copy_attributes(EdgeId from, EdgeId to);
  /// Halfedge properties are per-corner attributes: the corner at to_vertex(h) in face(h).
  void copy_attributes(HalfedgeId from, HalfedgeId to);

  // --- deletion
  bool is_deleted(VertexId v) const { return vdeleted_[v] != 0; }
  bool is_deleted(HalfedgeId h) const { return edeleted_[edge(h)] != 0; }
  bool is_deleted(EdgeId e) const { return edeleted_[e] != 0; }
  bool is_deleted(FaceId f) const { return fdeleted_[f] != 0; }
  /// Marks an isolated or to-be-isolated vertex deleted (connectivity is the caller's).
  void mark_deleted(VertexId v);
  void mark_deleted(EdgeId e);
  void mark_deleted(FaceId f);
  /// Deletes a face; edges and vertices left without faces are deleted too.
  void delete_face(FaceId f);
  /// Deletes every face around v, then v.
  void delete_vertex(VertexId v);
  /// Removes deleted elements and renumbers the rest, keeping their relative order.
  void garbage_collection();
  /// Removes deleted elements and renumbers the rest in the given orders: the new vertex i is
  /// the old vertex_order[i], and so on. Each order lists every live element once (else
  /// std::logic_error, and the mesh is unchanged); properties and connectivity follow.
  void reorder(const std::vector<uint32_t>& vertex_order, const std::vector<uint32_t>& edge_order,
               const std::vector<uint32_t>& face_order);
  /// Renumbers the halfedges: the new halfedge h is the old old_of_new[h]. A permutation that
  /// keeps pairs (old_of_new[h ^ 1] == old_of_new[h] ^ 1), so edges are renumbered with them;
  /// properties and connectivity follow. The caller checks it is one (read_snapshot does).
  void relabel_halfedges(const std::vector<uint32_t>& old_of_new);
  /// Empties the mesh and keeps only the built-in properties.
  void clear();

  // Direct access for bulk algorithms that build or read whole arrays.
  std::vector<HalfedgeConnectivity>& halfedge_connectivity() { return hconn_.vector(); }
  const std::vector<HalfedgeConnectivity>& halfedge_connectivity() const { return hconn_.vector(); }
  std::vector<VertexConnectivity>& vertex_connectivity() { return vconn_.vector(); }
  std::vector<FaceConnectivity>& face_connectivity() { return fconn_.vector(); }

  /// Sets the sizes of all arrays at once, for bulk construction; all elements are live.
  void resize_for_build(size_t vertices, size_t edges, size_t faces);

 private:
  void bind_builtin_properties();
  void remove_user(PropertyContainer& c, const std::string& name);
  // Keeps the listed elements, in the listed orders (garbage_collection and reorder).
  void renumber(const std::vector<uint32_t>& vkeep, const std::vector<uint32_t>& ekeep,
                const std::vector<uint32_t>& fkeep);

  PropertyContainer vprops_, hprops_, eprops_, fprops_;
  VertexProperty<VertexConnectivity> vconn_;
  HalfedgeProperty<HalfedgeConnectivity> hconn_;
  FaceProperty<FaceConnectivity> fconn_;
  VertexProperty<Vec3> points_;
  VertexProperty<uint8_t> vdeleted_;
  EdgeProperty<uint8_t> edeleted_;
  FaceProperty<uint8_t> fdeleted_;
  size_t deleted_vertices_ = 0, deleted_edges_ = 0, deleted_faces_ = 0;
};

// --- inline definitions that need the full class
inline HalfedgeId RotateCcw::operator()(const HalfedgeMesh& m, HalfedgeId h) const {
  return m.ccw_rotated(h);
}
inline HalfedgeId NextInFace::operator()(const HalfedgeMesh& m, HalfedgeId h) const {
  return m.next(h);
}
inline VertexId ToVertexOf::operator()(const HalfedgeMesh& m, HalfedgeId h) const {
  return m.to_vertex(h);
}
inline FaceId FaceOf::operator()(const HalfedgeMesh& m, HalfedgeId h) const {
  return m.face(h);
}
inline EdgeId EdgeOf::operator()(const HalfedgeMesh& m, HalfedgeId h) const {
  return m.edge(h);
}

// Inline: the remesher and the flips ask for valences in their inner loops, and in
// WebAssembly an out-of-line call there showed in the profile.
inline size_t HalfedgeMesh::valence(VertexId v) const {
  size_t n = 0;
  for (HalfedgeId h : halfedges(v)) {
    (void)h;
    ++n;
  }
  return n;
}

template <>
inline void ElementIterator<VertexId>::skip_deleted() {
  while (index_ < end_ && mesh_->is_deleted(VertexId(index_))) ++index_;
}
template <>
inline void ElementIterator<HalfedgeId>::skip_deleted() {
  while (index_ < end_ && mesh_->is_deleted(HalfedgeId(index_))) ++index_;
}
template <>
inline void ElementIterator<EdgeId>::skip_deleted() {
  while (index_ < end_ && mesh_->is_deleted(EdgeId(index_))) ++index_;
}
template <>
inline void ElementIterator<FaceId>::skip_deleted() {
  while (index_ < end_ && mesh_->is_deleted(FaceId(index_))) ++index_;
}

}  // namespace polylab
