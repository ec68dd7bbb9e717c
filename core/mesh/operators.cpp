#include "core/mesh/operators.h"

#include <vector>

namespace polylab {

namespace {

bool is_triangle(const HalfedgeMesh& m, HalfedgeId h) {
  return !m.is_boundary(h) && m.next(m.next(m.next(h))) == h;
}

// Removes the edge of h, merging from(h) into to(h). Faces on both sides lose a corner.
void remove_edge_helper(HalfedgeMesh& m, HalfedgeId h) {
  const HalfedgeId hn = m.next(h), hp = m.prev(h);
  const HalfedgeId o = m.opposite(h), on = m.next(o), op = m.prev(o);
  const FaceId fh = m.face(h), fo = m.face(o);
  const VertexId vh = m.to_vertex(h), vo = m.to_vertex(o);

  std::vector<HalfedgeId> incoming;
  for (HalfedgeId hc : m.halfedges(vo)) incoming.push_back(m.opposite(hc));
  for (HalfedgeId hc : incoming) m.set_to_vertex(hc, vh);

  m.set_next(hp, hn);
  m.set_next(op, on);
  if (fh.is_valid()) m.set_halfedge(fh, hn);
  if (fo.is_valid()) m.set_halfedge(fo, on);
  if (m.halfedge(vh) == o) m.set_halfedge(vh, hn);
  m.adjust_outgoing_halfedge(vh);
  m.set_halfedge(vo, HalfedgeId());
  m.mark_deleted(vo);
  m.mark_deleted(m.edge(h));
}

// h and next(h) form a loop of two halfedges (a collapsed triangle): merge its two edges into
// one and delete the face.
void remove_loop_helper(HalfedgeMesh& m, HalfedgeId h0) {
  const HalfedgeId h1 = m.next(h0);
  const HalfedgeId o0 = m.opposite(h0), o1 = m.opposite(h1);
  const VertexId v0 = m.to_vertex(h0), v1 = m.to_vertex(h1);
  const FaceId fh = m.face(h0), fo = m.face(o0);

  m.set_next(h1, m.next(o0));
  m.set_next(m.prev(o0), h1);
  m.set_face(h1, fo);
  m.set_halfedge(v0, h1);
  m.adjust_outgoing_halfedge(v0);
  m.set_halfedge(v1, o1);
  m.adjust_outgoing_halfedge(v1);
  if (fo.is_valid() && m.halfedge(fo) == o0) m.set_halfedge(fo, h1);
  if (fh.is_valid()) m.mark_deleted(fh);
  m.mark_deleted(m.edge(h0));
}

}  // namespace

bool is_flip_ok(const HalfedgeMesh& m, EdgeId e) {
  if (m.is_deleted(e) || m.is_boundary(e)) return false;
  const HalfedgeId h0 = m.halfedge(e, 0), h1 = m.halfedge(e, 1);
  if (!is_triangle(m, h0) || !is_triangle(m, h1)) return false;
  const VertexId a = m.to_vertex(m.next(h0)), b = m.to_vertex(m.next(h1));
  if (a == b) return false;
  return !m.find_halfedge(a, b).is_valid();
}

void flip(HalfedgeMesh& m, EdgeId e) {
  const HalfedgeId a0 = m.halfedge(e, 0), b0 = m.halfedge(e, 1);
  const HalfedgeId a1 = m.next(a0), a2 = m.next(a1);
  const HalfedgeId b1 = m.next(b0), b2 = m.next(b1);
  const VertexId va0 = m.to_vertex(a0), va1 = m.to_vertex(a1);
  const VertexId vb0 = m.to_vertex(b0), vb1 = m.to_vertex(b1);
  const FaceId fa = m.face(a0), fb = m.face(b0);

  m.set_to_vertex(a0, va1);
  m.set_to_vertex(b0, vb1);
  m.set_next(a0, a2);
  m.set_next(a2, b1);
  m.set_next(b1, a0);
  m.set_next(b0, b2);
  m.set_next(b2, a1);
  m.set_next(a1, b0);
  m.set_face(a1, fb);
  m.set_face(b1, fa);
  m.set_halfedge(fa, a0);
  m.set_halfedge(fb, b0);
  if (m.halfedge(va0) == b0) m.set_halfedge(va0, a1);
  if (m.halfedge(vb0) == a0) m.set_halfedge(vb0, b1);
}

HalfedgeId insert_vertex(HalfedgeMesh& m, HalfedgeId h0, VertexId v) {
  const HalfedgeId h2 = m.next(h0);
  const HalfedgeId o0 = m.opposite(h0), o2 = m.prev(o0);
  const VertexId v2 = m.to_vertex(h0);
  const FaceId fh = m.face(h0), fo = m.face(o0);

  const HalfedgeId h1 = m.new_edge(v, v2);
  const HalfedgeId o1 = m.opposite(h1);
  // h1 takes over the corner at v2 from h0; the corners at v (h0, o1) start as copies of
  // their neighbours' until an algorithm interpolates them.
  m.copy_attributes(h0, h1);
  m.copy_attributes(o0, o1);
  m.copy_attributes(m.edge(h0), m.edge(h1));
  m.set_next(h1, h2);
  m.set_next(h0, h1);
  m.set_to_vertex(h0, v);
  m.set_face(h1, fh);
  m.set_next(o1, o0);
  m.set_next(o2, o1);
  m.set_face(o1, fo);

  m.set_halfedge(v2, o1);
  m.adjust_outgoing_halfedge(v2);
  m.set_halfedge(v, h1);
  m.adjust_outgoing_halfedge(v);
  if (fh.is_valid()) m.set_halfedge(fh, h0);
  if (fo.is_valid()) m.set_halfedge(fo, o1);
  return h1;
}

HalfedgeId insert_edge(HalfedgeMesh& m, HalfedgeId h0, HalfedgeId h1) {
  const VertexId v0 = m.to_vertex(h0), v1 = m.to_vertex(h1);
  const HalfedgeId h2 = m.next(h0), h3 = m.next(h1);
  const HalfedgeId h4 = m.new_edge(v0, v1);
  const HalfedgeId h5 = m.opposite(h4);
  const FaceId f0 = m.face(h0);
  const FaceId f1 = m.new_face();
  // Corner attributes: h4 is the corner at v1 (as h1 was), h5 the corner at v0 (as h0 is).
  m.copy_attributes(h1, h4);
  m.copy_attributes(h0, h5);
  m.copy_attributes(f0, f1);

  m.set_halfedge(f0, h0);
  m.set_halfedge(f1, h1);
  m.set_next(h0, h4);
  m.set_next(h4, h3);
  m.set_face(h4, f0);
  m.set_next(h1, h5);
  m.set_next(h5, h2);
  HalfedgeId h = h2;
  do {
    m.set_face(h, f1);
    h = m.next(h);
  } while (h != h2);
  return h4;
}

VertexId split_edge(HalfedgeMesh& m, EdgeId e, const Vec3& p) {
  const HalfedgeId h = m.halfedge(e, 0), o = m.halfedge(e, 1);
  const bool tri_h = is_triangle(m, h), tri_o = is_triangle(m, o);
  const VertexId v = m.new_vertex(p);
  // h now runs from(h) -> v, and `after` from v to the old to(h).
  const HalfedgeId after = insert_vertex(m, h, v);
  // In the face of h (now a quad from(h), v, to, apex): connect v to the apex.
  if (tri_h) insert_edge(m, h, m.next(after));
  // On the other side the face runs to(h) -> v -> from(h) -> apex.
  if (tri_o) {
    const HalfedgeId into_v = m.opposite(after);
    insert_edge(m, into_v, m.next(o));
  }
  m.adjust_outgoing_halfedge(v);
  return v;
}

bool is_collapse_ok(const HalfedgeMesh& m, HalfedgeId h) {
  if (m.is_deleted(h)) return false;
  const HalfedgeId o = m.opposite(h);
  const VertexId v0 = m.from_vertex(h), v1 = m.to_vertex(h);
  VertexId vl, vr;
  if (is_triangle(m, h)) {
    vl = m.to_vertex(m.next(h));
    // A triangle whose two other edges are both boundary would be left hanging by one vertex.
    if (m.is_boundary(m.opposite(m.next(h))) && m.is_boundary(m.opposite(m.prev(h)))) return false;
  }
  if (is_triangle(m, o)) {
    vr = m.to_vertex(m.next(o));
    if (m.is_boundary(m.opposite(m.next(o))) && m.is_boundary(m.opposite(m.prev(o)))) return false;
  }
  if (vl.is_valid() && vl == vr) return false;
  if (m.is_boundary(v0) && m.is_boundary(v1) && !m.is_boundary(h) && !m.is_boundary(o))
    return false;
  // Common neighbours of v0 and v1 must be the apexes of the triangles on h. v1's one-ring
  // is gathered once into a small array (valences are small), so this is O(valence^2) over
  // contiguous memory rather than a halfedge walk per neighbour.
  VertexId ring[64];
  size_t ring_size = 0;
  bool ring_complete = true;
  for (VertexId w : m.vertices(v1)) {
    if (ring_size == 64) {
      ring_complete = false;
      break;
    }
    ring[ring_size++] = w;
  }
  for (VertexId w : m.vertices(v0)) {
    if (w == v1 || w == vl || w == vr) continue;
    bool common = false;
    if (ring_complete) {
      for (size_t i = 0; i < ring_size && !common; ++i) common = ring[i] == w;
    } else {
      common = m.find_halfedge(w, v1).is_valid();
    }
    if (common) return false;
  }
  // No face other than those on h may contain both ends (it would use a vertex twice).
  const FaceId fh = m.face(h), fo = m.face(o);
  for (FaceId f : m.faces_with_gaps(v0)) {
    if (!f.is_valid() || f == fh || f == fo) continue;
    for (VertexId w : m.vertices(f))
      if (w == v1) return false;
  }
  // A tetrahedron-like configuration: vl and vr are joined by an edge whose faces are the
  // triangles (v0, vl, vr) and (v1, vl, vr); collapsing would glue those two together.
  if (vl.is_valid() && vr.is_valid()) {
    const HalfedgeId lr = m.find_halfedge(vl, vr);
    if (lr.is_valid() && is_triangle(m, lr) && is_triangle(m, m.opposite(lr))) {
      const VertexId a = m.to_vertex(m.next(lr)), b = m.to_vertex(m.next(m.opposite(lr)));
      if ((a == v0 && b == v1) || (a == v1 && b == v0)) return false;
    }
  }
  return true;
}

void collapse(HalfedgeMesh& m, HalfedgeId h) {
  const HalfedgeId h1 = m.prev(h);
  const HalfedgeId o = m.opposite(h);
  const HalfedgeId o1 = m.next(o);
  remove_edge_helper(m, h);
  if (m.next(m.next(h1)) == h1) remove_loop_helper(m, h1);
  if (m.next(m.next(o1)) == o1) remove_loop_helper(m, o1);
}

VertexId split_face(HalfedgeMesh& m, FaceId f, const Vec3& p) {
  const VertexId v = m.new_vertex(p);
  const HalfedgeId hend = m.halfedge(f);
  HalfedgeId h = m.next(hend);
  HalfedgeId hold = m.new_edge(m.to_vertex(hend), v);
  m.copy_attributes(hend, m.opposite(hold));  // the corner at to(hend) in the last triangle
  m.set_next(hend, hold);
  m.set_face(hold, f);
  hold = m.opposite(hold);
  while (h != hend) {
    const HalfedgeId hnext = m.next(h);
    const FaceId fnew = m.new_face();
    m.copy_attributes(f, fnew);
    m.set_halfedge(fnew, h);
    const HalfedgeId hnew = m.new_edge(m.to_vertex(h), v);
    m.copy_attributes(h, m.opposite(hnew));  // the corner at to(h) in the next triangle
    m.set_next(hnew, hold);
    m.set_next(hold, h);
    m.set_next(h, hnew);
    m.set_face(hnew, fnew);
    m.set_face(hold, fnew);
    m.set_face(h, fnew);
    hold = m.opposite(hnew);
    h = hnext;
  }
  m.set_next(hold, hend);
  m.set_next(m.next(hend), hold);
  m.set_face(hold, f);
  m.set_halfedge(v, hold);
  return v;
}

}  // namespace polylab
