// Dual contouring (Ju, Losasso, Schaefer and Warren 2002): a vertex in each cell where the
// field changes sign, placed at the minimum of the quadratic error of the tangent planes at the
// cell's edge crossings (Hermite data from the field's gradient), and one quad per crossed
// edge joining the four cells around it. Planes meeting at an edge or a corner put the vertex
// on it, so sharp features survive that marching cubes would bevel. A cell gets one vertex per
// connected piece of its marching-cubes contour (Nielson 2004), not one in all: two sheets
// passing through a cell stay apart, and the surface is a manifold.
#pragma once

#include "core/error.h"
#include "core/isosurface/scalar_grid.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct DualContouringParams {
  double iso = 0;
  /// Pull of the cell vertex toward the crossings' mean, relative to the QEF's scale: keeps
  /// the solve well posed on flat and straight regions.
  double regularization = 0.02;
};

struct DualContouringReport {
  size_t non_manifold_repairs = 0;  // edges and vertices split so the result is a manifold
};

/// Quads split into triangles along their shorter diagonal, oriented with normals toward
/// increasing values. Cells with an unknown (NaN) corner get no vertex. Any non-manifold
/// configuration left (a quad folding onto itself) is split apart and counted. O(cells).
HalfedgeMesh dual_contouring(const ScalarGrid& grid, const DualContouringParams& params,
                             Progress& progress, DualContouringReport* report = nullptr);

}  // namespace polylab
