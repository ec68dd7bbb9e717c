// The Voronoi diagram of points in the plane as the dual of their Delaunay triangulation
// (Bærentzen et al. 2012, ch. 14): each site's cell is the polygon of the circumcentres of its
// triangles, unbounded cells of hull sites closed along their hull edges' outward normals, all
// clipped to a box. Cells share their vertices, so together they tile the box.
#pragma once

#include <cstdint>
#include <vector>

#include "core/delaunay/delaunay_2d.h"

namespace polylab {

struct VoronoiCells {
  std::vector<Vec2> vertices;
  /// Counter-clockwise polygons, by vertex index; site[c] is cell c's point.
  std::vector<std::vector<uint32_t>> cells;
  std::vector<uint32_t> site;
};

/// The centre of the circle through a, b and c (not on one line).
Vec2 circumcentre(const Vec2& a, const Vec2& b, const Vec2& c);

/// The cells of the points the triangulation `d` uses, clipped to the box [lo, hi], which must
/// hold them all.
VoronoiCells voronoi_cells(const std::vector<Vec2>& points, const Delaunay2d& d, const Vec2& lo,
                           const Vec2& hi);

}  // namespace polylab
