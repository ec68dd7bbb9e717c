// The convex hull of points in space by quickhull (Barber, Dobkin and Huhdanpaa 1996; Bærentzen
// et al. 2012, Guide to Computational Geometry Processing, ch. 13): a tetrahedron, then face by
// face the farthest point outside it, the faces it sees removed and the horizon joined to it,
// the points outside the removed faces handed to the new ones (conflict lists, expected
// O(n log n)). Every decision of which side a point is on is the exact orient3d, so duplicates,
// collinear and coplanar points give a valid hull; distances only choose the next point.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct ConvexHull3d {
  /// Outward triangles (counter-clockwise seen from outside), by point index.
  std::vector<std::array<uint32_t, 3>> triangles;
  /// All points lie in one plane (or on a line, or are one point): no solid hull.
  bool flat = false;
};

ConvexHull3d convex_hull_3d(const std::vector<Vec3>& points, Progress& progress);

}  // namespace polylab
