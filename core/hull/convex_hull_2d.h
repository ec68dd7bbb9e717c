// The convex hull of points in the plane by Andrew's monotone chain (Andrew 1979; Bærentzen et
// al. 2012, Guide to Computational Geometry Processing, ch. 13), on the exact orientation
// predicate: duplicates, collinear points and points differing in the last bit give the same
// hull as exact arithmetic would. O(n log n).
#pragma once

#include <cstdint>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// The indices of the hull's corners, counter-clockwise, starting at the lowest-leftmost point.
/// Points on the hull's edges are not corners. Two indices if all points are collinear (the
/// segment's ends), one if they are all equal, none for no points.
std::vector<uint32_t> convex_hull_2d(const std::vector<Vec2>& points);

}  // namespace polylab
