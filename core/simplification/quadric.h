// What both of simplify_qem's collapse loops share (internal to core/simplification): the
// quadric, the new vertex's position, the test of a face that a collapse moves, the initial
// quadrics with their constraint planes, and the blending of vertex attributes.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/simplification/qem_simplification.h"

namespace polylab::qem {

// A symmetric 4x4 quadric x^T A x + 2 b^T x + c: the sum of squared distances to planes.
struct Quadric {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;

  static Quadric plane(const Vec3& n, double d, double weight) {
    Quadric q;
    q.a00 = weight * n.x() * n.x();
    q.a01 = weight * n.x() * n.y();
    q.a02 = weight * n.x() * n.z();
    q.a11 = weight * n.y() * n.y();
    q.a12 = weight * n.y() * n.z();
    q.a22 = weight * n.z() * n.z();
    q.b0 = weight * n.x() * d;
    q.b1 = weight * n.y() * d;
    q.b2 = weight * n.z() * d;
    q.c = weight * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
    b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c;
    return *this;
  }
  // Field by field rather than as a copy then +=: in WebAssembly (without bulk memory) a copy
  // of the 80-byte struct is a call to memcpy, a large part of a simplification's profile.
  Quadric operator+(const Quadric& o) const {
    Quadric q;
    q.a00 = a00 + o.a00, q.a01 = a01 + o.a01, q.a02 = a02 + o.a02, q.a11 = a11 + o.a11;
    q.a12 = a12 + o.a12, q.a22 = a22 + o.a22, q.b0 = b0 + o.b0, q.b1 = b1 + o.b1;
    q.b2 = b2 + o.b2, q.c = c + o.c;
    return q;
  }
  double eval(const Vec3& x) const {
    const double ax = a00 * x.x() + a01 * x.y() + a02 * x.z();
    const double ay = a01 * x.x() + a11 * x.y() + a12 * x.z();
    const double az = a02 * x.x() + a12 * x.y() + a22 * x.z();
    return std::max(
        0.0, x.x() * ax + x.y() * ay + x.z() * az + 2 * (b0 * x.x() + b1 * x.y() + b2 * x.z()) + c);
  }
  // The minimizer, regularized toward `near`: (A + e I) x = -b + e near with e = 1e-3 of A's
  // trace. Where the quadric is well conditioned this is its optimum (to 1e-3); in directions
  // where it is flat (nearly coplanar planes, valleys) the vertex stays at `near` instead of
  // running off, like the truncated pseudo-inverse of Lindstrom (2000). A is positive
  // semidefinite, so A + e I is definite with a condition number of at most about 3000:
  // Cramer's rule (the adjugate over the determinant) is accurate for it, and needs one
  // division where a Cholesky solve has three in a dependent chain; this runs once per edge
  // and pass.
  Vec3 minimizer(const Vec3& near) const {
    const double e = 1e-3 * (a00 + a11 + a22) + 1e-300;
    const double m00 = a00 + e, m11 = a11 + e, m22 = a22 + e;
    const double r0 = -b0 + e * near.x(), r1 = -b1 + e * near.y(), r2 = -b2 + e * near.z();
    const double c00 = m11 * m22 - a12 * a12, c01 = a02 * a12 - a01 * m22,
                 c02 = a01 * a12 - a02 * m11, c11 = m00 * m22 - a02 * a02,
                 c12 = a01 * a02 - m00 * a12, c22 = m00 * m11 - a01 * a01;
    const double inv = 1 / (m00 * c00 + a01 * c01 + a02 * c02);
    const double x0 = (c00 * r0 + c01 * r1 + c02 * r2) * inv,
                 x1 = (c01 * r0 + c11 * r1 + c12 * r2) * inv,
                 x2 = (c02 * r0 + c12 * r1 + c22 * r2) * inv;
    const Vec3 x(x0, x1, x2);
    return x.allFinite() ? x : near;
  }
};

/// Where the merged quadric q of an edge (pa, pb) puts the new vertex, and its error. The
/// regularized minimizer is pulled slightly toward the midpoint; where an endpoint is exactly
/// right (a corner held by constraint planes) or better, that endpoint wins. The midpoint
/// itself never does: the minimizer minimizes q(x) + e |x - mid|^2, so q there is at most
/// q(mid). Recomputed when needed rather than stored: a few dozen flops are cheaper than a
/// cache miss into an array. Always inlined: in WebAssembly its call, the arguments passed
/// through the stack, stood out in the profile of the batched loop.
__attribute__((always_inline)) inline Vec3 best_position(const Quadric& q, const Vec3& pa,
                                                         const Vec3& pb, double& error) {
  const Vec3 mid = 0.5 * (pa + pb);
  Vec3 best = q.minimizer(mid);
  error = q.eval(best);
  for (const Vec3& x : {pa, pb}) {
    const double e = q.eval(x);
    if (e < error) best = x, error = e;
  }
  return best;
}

/// Whether a triangle (p0, p1, p2) whose corner p0 moves to x stays good: not degenerate, not
/// turned by more than 60 degrees (nor flipped), and within the aspect-ratio cap (0: none).
bool moved_face_ok(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& x,
                   double max_aspect_ratio);

/// A triangle mesh's index buffer: per face, in face order, the vertices from(h), to(h) and
/// to(next(h)) of its halfedge h. Throws InputError on a face that is not a triangle.
std::vector<uint32_t> triangle_corners(const HalfedgeMesh& mesh);

/// The quadrics of a triangle mesh's vertices: the planes of their faces (given by the mesh's
/// triangle_corners), unweighted, and heavily weighted planes through boundary edges (when
/// preserved) and feature edges, whose vertices are marked constrained.
struct InitialQuadrics {
  std::vector<Quadric> quadric;
  std::vector<uint8_t> constrained;
};
InitialQuadrics initial_quadrics(const HalfedgeMesh& mesh, const std::vector<uint32_t>& corners,
                                 const QemParams& params);

/// The vertex attributes simplify_qem blends along a collapsed edge: normals, colours and
/// per-vertex texture coordinates, as far as the mesh has them.
class VertexBlend {
 public:
  explicit VertexBlend(HalfedgeMesh& mesh);
  /// The kept vertex `to` takes the attributes at the point of edge (from, to) nearest x;
  /// returns that point's parameter t (0 at from, 1 at to).
  double merge(VertexId from, VertexId to, const Vec3& x);

 private:
  HalfedgeMesh& m_;
  VertexProperty<Vec3> normal_;
  VertexProperty<Eigen::Vector3f> color_;
  VertexProperty<Vec2> texcoord_;
};

/// The batched collapse loop on compact arrays (core/simplification/batched_collapses.cpp):
/// used by simplify_qem when the distance is not tracked and there are no corner UVs. It
/// takes over the mesh's triangle_corners as its index buffer.
QemReport batched_collapses(HalfedgeMesh& mesh, const QemParams& params,
                            std::vector<uint32_t> corners, InitialQuadrics& q, Progress& progress);

}  // namespace polylab::qem
