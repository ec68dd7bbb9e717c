// The alpha shape of a point set (Edelsbrunner and Mücke 1994, "Three-dimensional alpha
// shapes"): the boundary of its alpha complex, the simplices of the Delaunay
// tetrahedralization that an empty ball of radius alpha can touch. A tetrahedron belongs when
// its circumradius is below alpha; a triangle when one of its tetrahedra belongs, or when its
// circumradius is below alpha and its smallest circumsphere holds no point (it is not attached
// to the tetrahedra beside it). The surface is the outer one: the triangles of the complex
// that the outside (what such a ball reaches from far away) touches. That is the boundary of
// the solid part and the sheets the complex has where points sample a surface rather than
// fill a volume, as scans do; voids inside, and the inner sides of thin solid slivers that
// noise makes under a scanned surface, are left out, so a scanned closed surface comes out as
// one closed surface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct AlphaShape {
  /// Triangles by point index, facing the outside, and turned consistently across sheets
  /// that have the outside on both sides.
  std::vector<std::array<uint32_t, 3>> triangles;
  size_t tetrahedra = 0;        // in the Delaunay tetrahedralization
  size_t solid_tetrahedra = 0;  // of them in the complex
  size_t duplicates = 0;
};

/// InputError where the points have no tetrahedralization (fewer than four, or coplanar).
AlphaShape alpha_shape(const std::vector<Vec3>& points, double alpha, Progress& progress);

}  // namespace polylab
