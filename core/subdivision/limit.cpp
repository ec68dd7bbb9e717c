#include "core/subdivision/limit.h"

#include <cmath>
#include <string>

#include "core/mesh/measures.h"
#include "core/subdivision/loop.h"

namespace polylab {

namespace {

// The one-ring of v as outgoing halfedges, counter-clockwise. For a boundary vertex it runs
// over its faces from one boundary neighbour (ring[0]) to the other (ring.back()).
std::vector<HalfedgeId> ring_of(const HalfedgeMesh& m, VertexId v) {
  std::vector<HalfedgeId> ring;
  HalfedgeId start = m.halfedge(v);
  for (HalfedgeId h : m.halfedges(v))
    if (m.is_boundary(h)) start = h;
  // Turning counter-clockwise from the outgoing boundary halfedge crosses the hole first.
  HalfedgeId h = m.is_boundary(start) ? m.ccw_rotated(start) : start;
  do {
    ring.push_back(h);
    h = m.ccw_rotated(h);
  } while (h != (m.is_boundary(start) ? m.ccw_rotated(start) : start));
  // For a boundary vertex the walk ends with the boundary halfedge itself.
  return ring;
}

Vec3 oriented(const Vec3& n, const Vec3& reference) {
  const Vec3 u = n.norm() > 0 ? n.normalized() : reference.normalized();
  return u.dot(reference) < 0 ? -u : u;
}

// Across a boundary at a vertex with k faces and ring p_0 .. p_k (p_0, p_k on the boundary):
// Hoppe et al. 1994's tangent mask.
Vec3 loop_boundary_across(const HalfedgeMesh& m, VertexId v, const std::vector<HalfedgeId>& ring) {
  const size_t k = ring.size() - 1;
  auto p = [&](size_t i) -> const Vec3& { return m.position(m.to_vertex(ring[i])); };
  if (k == 1) return p(0) + p(1) - 2 * m.position(v);
  const double theta = M_PI / double(k);
  Vec3 t = std::sin(theta) * (p(0) + p(k));
  for (size_t i = 1; i < k; ++i)
    t += (2 * std::cos(theta) - 2) * std::sin(double(i) * theta) * p(i);
  return t;
}

}  // namespace

LimitResult limit_surface(const HalfedgeMesh& m, LimitScheme scheme) {
  const bool loop = scheme == LimitScheme::Loop;
  for (FaceId f : m.faces())
    if (m.valence(f) != (loop ? 3u : 4u))
      throw InputError(loop ? "the Loop limit needs triangles; face " + std::to_string(f.idx()) +
                                  " is not one: run mesh.triangulate first"
                            : "the Catmull-Clark limit needs quads; face " +
                                  std::to_string(f.idx()) +
                                  " is not one: run subdivide.catmull_clark once first");
  if (m.n_faces() == 0) throw InputError("the limit surface needs a mesh with faces");

  LimitResult out;
  out.positions = m.positions();
  out.normals.assign(m.vertices_size(), Vec3::Zero());
  const std::vector<Vec3> reference = vertex_normals(m);
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const Vec3& p = m.position(v);
    const std::vector<HalfedgeId> ring = ring_of(m, v);
    const size_t n = ring.size();
    auto q = [&](size_t i) -> const Vec3& { return m.position(m.to_vertex(ring[i % n])); };
    if (m.is_boundary(v)) {
      // The boundary curve's cubic B-spline: (a + 4 v + b) / 6, tangent b - a. The ring starts
      // at the outgoing boundary halfedge and ends at the other boundary neighbour.
      // A vertex of a single face is a corner of the boundary curve, and stays.
      const Vec3 &a = q(0), &b = q(n - 1);
      out.positions[v.idx()] = n == 2 ? p : Vec3((a + 4 * p + b) / 6);
      Vec3 across;
      if (loop) {
        across = loop_boundary_across(m, v, ring);
      } else {
        // The interior neighbours' mean, less its component along the boundary.
        Vec3 inner = Vec3::Zero();
        for (size_t i = 1; i + 1 < n; ++i) inner += q(i);
        across = n > 2 ? Vec3(inner / double(n - 2) - p) : Vec3(a + b - 2 * p);
      }
      out.normals[v.idx()] = oriented((b - a).cross(across), reference[v.idx()]);
      continue;
    }
    Vec3 t1 = Vec3::Zero(), t2 = Vec3::Zero();
    if (loop) {
      const double beta = loop_beta(n);
      const double gamma = 1 / (double(n) + 3 / (8 * beta));
      Vec3 sum = Vec3::Zero();
      for (size_t i = 0; i < n; ++i) {
        sum += q(i);
        const double angle = 2 * M_PI * double(i) / double(n);
        t1 += std::cos(angle) * q(i);
        t2 += std::sin(angle) * q(i);
      }
      out.positions[v.idx()] = (1 - double(n) * gamma) * p + gamma * sum;
    } else {
      // Edge neighbours e_i and, in the quad between e_i and e_{i+1}, the diagonal d_i.
      Vec3 edges = Vec3::Zero(), diagonals = Vec3::Zero();
      const double a =
          1 + std::cos(2 * M_PI / double(n)) +
          std::cos(M_PI / double(n)) * std::sqrt(2 * (9 + std::cos(2 * M_PI / double(n))));
      for (size_t i = 0; i < n; ++i) {
        // ring[i] goes v -> e_i; the face to its left is the quad (v, e_i, d_i, e_{i+1}).
        const Vec3& d = m.position(m.to_vertex(m.next(ring[i])));
        edges += q(i);
        diagonals += d;
        const double c0 = std::cos(2 * M_PI * double(i) / double(n));
        const double c1 = std::cos(2 * M_PI * double(i + 1) / double(n));
        const double s0 = std::sin(2 * M_PI * double(i) / double(n));
        const double s1 = std::sin(2 * M_PI * double(i + 1) / double(n));
        t1 += a * c0 * q(i) + (c0 + c1) * d;
        t2 += a * s0 * q(i) + (s0 + s1) * d;
      }
      const double nn = double(n);
      out.positions[v.idx()] = (nn * nn * p + 4 * edges + diagonals) / (nn * (nn + 5));
    }
    out.normals[v.idx()] = oriented(t1.cross(t2), reference[v.idx()]);
  }
  return out;
}

}  // namespace polylab
