// The Delaunay triangulation of points in the plane by randomized incremental insertion
// (Bowyer 1981, Watson 1981; Bærentzen et al. 2012, Guide to Computational Geometry
// Processing, ch. 14): points in a biased randomized insertion order sorted along a Hilbert
// curve (Amenta, Choi and Rote 2003), each located by a visibility walk from the last one
// (ch. 12), the triangles whose circumcircle holds it removed and their cavity joined to it.
// The outside of the hull is closed by ghost triangles on a vertex at infinity, so points
// outside the hull need no enclosing triangle; every decision is an exact predicate.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct Delaunay2d {
  /// Counter-clockwise triangles by point index.
  std::vector<std::array<uint32_t, 3>> triangles;
  /// Points not used because an earlier point is at the same place.
  size_t duplicates = 0;
};

/// InputError for fewer than three distinct points or all of them on one line.
Delaunay2d delaunay_2d(const std::vector<Vec2>& points, Progress& progress);

}  // namespace polylab
