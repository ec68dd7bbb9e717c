// Exact geometric predicates for the decisions of hulls and Delaunay triangulations: the sign
// of the orientation and in-circle / in-sphere determinants of double-precision points,
// evaluated in floating point when an error bound proves the sign, and otherwise exactly in
// expansion arithmetic (Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast
// robust geometric predicates": two-sum, two-product by Dekker's split, expansion sums and
// scaling; the filters are his error bounds). Exact as long as no product overflows or
// underflows.
#pragma once

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// +1 if a, b, c turn counter-clockwise (c left of the line a -> b), -1 clockwise, 0 collinear.
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c);

/// orient2d under simulation of simplicity (Edelsbrunner and Mücke 1990): the points are taken
/// as perturbed by ever smaller amounts in the order of their indices, so distinct indices are
/// never collinear and every answer is consistent with one perturbed configuration; where
/// orient2d is not 0 the two agree. Needs ia, ib, ic distinct.
int orient2d_sos(const Vec2& a, const Vec2& b, const Vec2& c, uint32_t ia, uint32_t ib,
                 uint32_t ic);

/// +1 if d lies below the plane through a, b, c, seen counter-clockwise from above (that is,
/// on the side opposite to (b - a) x (c - a)), -1 above, 0 coplanar.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// orient3d under simulation of simplicity, as orient2d_sos: coordinate k of the point of rank
/// m among the indices moves by eps^(2^(3m + k)); never 0 for distinct indices.
int orient3d_sos(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, uint32_t ia,
                 uint32_t ib, uint32_t ic, uint32_t id);

/// For a, b, c counter-clockwise: +1 if d lies inside their circumcircle, -1 outside, 0 on it
/// (the signs swap for a clockwise triangle).
int incircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

/// For orient3d(a, b, c, d) > 0: +1 if e lies inside the sphere through a, b, c, d, -1
/// outside, 0 on it (the signs swap when the orientation is negative).
int insphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e);

/// incircle and insphere under symbolic perturbation of the lifting (Edelsbrunner and Seidel
/// 1986; Devillers and Teillaud 2011): each point is lifted to the paraboloid and then raised
/// by an infinitesimal that grows with its index, so ties on a circle (sphere) are broken as a
/// regular triangulation with those weights would, consistently for every query; where the
/// exact test is not 0 the two agree. Needs distinct indices. 0 only when every three of the
/// points lie on one line (every four in one plane), where no triangle (tetrahedron) is asked
/// about anyway.
int incircle_sos(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, uint32_t ia,
                 uint32_t ib, uint32_t ic, uint32_t id);
int insphere_sos(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e,
                 uint32_t ia, uint32_t ib, uint32_t ic, uint32_t id, uint32_t ie);

namespace predicates_detail {
/// How often the exact fallback ran, for tests that check the filters let easy cases through.
extern thread_local long exact_evaluations;
}  // namespace predicates_detail

}  // namespace polylab
