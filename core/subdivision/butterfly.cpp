#include "core/subdivision/butterfly.h"

#include <cmath>
#include <vector>

namespace polylab {

namespace {

// The vertex beyond the edge of halfedge h from the face of h (the wing of the butterfly), or
// the mirror image of h's opposite corner across the edge if the edge is on the boundary.
Vec3 wing(const HalfedgeMesh& m, HalfedgeId h) {
  const HalfedgeId o = m.opposite(h);
  const Vec3 &a = m.position(m.from_vertex(h)), &b = m.position(m.to_vertex(h));
  if (m.is_boundary(o)) return a + b - m.position(m.to_vertex(m.next(h)));
  return m.position(m.to_vertex(m.next(o)));
}

// The 8-point stencil of the interior edge of h: 1/2 on its ends, 1/8 on the two opposite
// corners, -1/16 on the four wings.
Vec3 eight_point(const HalfedgeMesh& m, HalfedgeId h) {
  const HalfedgeId o = m.opposite(h);
  const Vec3 &a = m.position(m.from_vertex(h)), &b = m.position(m.to_vertex(h));
  const Vec3& c = m.position(m.to_vertex(m.next(h)));
  const Vec3& d = m.position(m.to_vertex(m.next(o)));
  const Vec3 wings =
      wing(m, m.next(h)) + wing(m, m.prev(h)) + wing(m, m.next(o)) + wing(m, m.prev(o));
  return 0.5 * (a + b) + 0.125 * (c + d) - wings / 16;
}

// The stencil of an interior extraordinary vertex v of valence k for its edge towards the
// head of h (Zorin et al. 1996): 3/4 on v and s_j on the ring, counted from that head.
Vec3 extraordinary(const HalfedgeMesh& m, HalfedgeId h) {
  const VertexId v = m.from_vertex(h);
  std::vector<Vec3> ring;
  HalfedgeId g = h;
  do {
    ring.push_back(m.position(m.to_vertex(g)));
    g = m.ccw_rotated(g);
  } while (g != h);
  const size_t k = ring.size();
  Vec3 q = 0.75 * m.position(v);
  if (k == 3) {
    q += (5.0 / 12) * ring[0] - (1.0 / 12) * (ring[1] + ring[2]);
  } else if (k == 4) {
    q += (3.0 / 8) * ring[0] - (1.0 / 8) * ring[2];
  } else {
    for (size_t j = 0; j < k; ++j) {
      const double t = 2 * M_PI * double(j) / double(k);
      q += ((0.25 + std::cos(t) + 0.5 * std::cos(2 * t)) / double(k)) * ring[j];
    }
  }
  return q;
}

// The 4-point rule along a sharp curve p0, a, b, p3: 9/16 on the ends, -1/16 beyond.
Vec3 four_point(const Vec3& before, const Vec3& a, const Vec3& b, const Vec3& after) {
  return (9.0 / 16) * (a + b) - (before + after) / 16;
}

HalfedgeMesh butterfly_level(const HalfedgeMesh& m, LevelState& state,
                             const SubdivisionParams& params, Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  const std::vector<VertexClass> classes = classify_vertices(m, sharp, params.boundary);
  Refinement r(m, Refinement::Split::Triangles);  // old vertices stay where they are
  for (EdgeId e : m.edges()) {
    HalfedgeId h = m.halfedge(e, 0);
    if (m.is_boundary(h)) h = m.opposite(h);
    const VertexId a = m.from_vertex(h), b = m.to_vertex(h);
    const Vec3 &pa = m.position(a), &pb = m.position(b);
    Vec3 q;
    if (sharp[e.idx()]) {
      // Along the curve where both ends continue it; an end of the curve is mirrored.
      const bool smooth = params.boundary == SubdivisionBoundary::Smooth || !m.is_boundary(e);
      q = smooth ? four_point(curve_point_beyond(m, classes, a, b), pa, pb,
                              curve_point_beyond(m, classes, b, a))
                 : Vec3(0.5 * (pa + pb));
    } else if (m.is_boundary(a) || m.is_boundary(b)) {
      q = eight_point(m, h);
    } else {
      const bool ra = m.valence(a) == 6, rb = m.valence(b) == 6;
      if (ra && rb)
        q = eight_point(m, h);
      else if (rb)
        q = extraordinary(m, h);
      else if (ra)
        q = extraordinary(m, m.opposite(h));
      else
        q = 0.5 * (extraordinary(m, h) + extraordinary(m, m.opposite(h)));
    }
    r.positions[r.edge_point(e)] = q;
  }
  progress.step(0.4, "edge points");
  return r.build(state, progress);
}

}  // namespace

HalfedgeMesh subdivide_butterfly(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress) {
  require_faces(mesh, 3, "Butterfly subdivision");
  return subdivide_levels(mesh, params, 4, progress, butterfly_level);
}

}  // namespace polylab
