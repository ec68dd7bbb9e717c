// Shared geometry of a chart being flattened: its boundary in order, triangles in their own
// plane, and the check that rejects what no flattening can handle.
#pragma once

#include <array>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// The boundary vertices of a disc in the order that runs counter-clockwise around the
/// faces (the orientation a flattening must give them). InputError unless one loop.
std::vector<VertexId> disc_boundary(const HalfedgeMesh& disc);

/// Throws InputError naming the first triangle with zero area or a zero-length edge (relative
/// to the chart's size), or a face that is not a triangle: such triangles have no angles,
/// and every flattening weight would be infinite or NaN.
void require_flattenable(const HalfedgeMesh& disc);

/// A triangle laid out isometrically in its plane: corner 0 at the origin, corner 1 on the
/// positive x axis, corner 2 above it.
std::array<Vec2, 3> planar_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// Twice the signed area of a triangle in the plane.
inline double signed_area2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// The corners of face f (a triangle): its vertices in order.
std::array<VertexId, 3> triangle_vertices(const HalfedgeMesh& mesh, FaceId f);

/// Checks that every coordinate is finite (the solver worked) and gives the map positive
/// orientation (mirrors it when the total signed area is negative).
void finish_flattening(const HalfedgeMesh& disc, std::vector<Vec2>& uv, const char* method);

}  // namespace polylab
