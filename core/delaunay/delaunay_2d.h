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
#include <utility>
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

struct Delaunay2dParams {
  /// Segments (pairs of point indices) the triangulation must contain: the constrained
  /// Delaunay triangulation (Chew 1989), each segment inserted by removing the triangles it
  /// crosses and retriangulating the two sides (Anglada 1997).
  std::vector<std::pair<uint32_t, uint32_t>> constraints;
  /// Keep only the triangles inside the constraints (an odd number of them away from the
  /// outside), so a mesh's boundary loops cut away the outside and its holes.
  bool inside_only = false;
};

/// The order delaunay_2d inserts the points in: biased randomized, rounds sorted along the
/// Hilbert curve of the points' box. Not empty points.
std::vector<uint32_t> delaunay_2d_order(const std::vector<Vec2>& points);

/// InputError for fewer than three distinct points, all of them on one line, or constraints
/// that cross.
Delaunay2d delaunay_2d(const std::vector<Vec2>& points, const Delaunay2dParams& params,
                       Progress& progress);

}  // namespace polylab
