// Volumetric reconstruction by the level-set method, in the form of Whitaker (1998, "A
// level-set approach to 3D reconstruction from range data"): an implicit surface, started
// from the signed distance S of the oriented points (Hoppe et al. 1992) where the points are
// near and from a screened Poisson surface of them elsewhere (so that open scans, holes and
// uneven density never leave the start open), evolves by
// phi_t = w (S - phi) + smoothness h kappa |grad phi|, a data term that holds it to the
// points' tangent planes where the band knows them, and mean-curvature tension that smooths
// noise and spans gaps where it does not. As in Zhao, Osher and Fedkiw (2001), updates are
// confined to a narrow band and phi is re-initialized to a signed distance every few steps.
// (We tried Zhao's convection along the gradient of the unsigned distance too; on thin parts
// such as the bunny's ears the grid's distance gradient is unreliable and the surface eroded.)
// Marching cubes gives the mesh.
#pragma once

#include <functional>
#include <vector>

#include "core/error.h"
#include "core/isosurface/scalar_grid.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct LevelSetParams {
  int resolution = 128;      // grid cells along the longest side of the points' box
  int iterations = 40;       // evolution steps
  double smoothness = 0.25;  // curvature weight, in cells: larger fills gaps and smooths more
  double data_weight = 1;    // pull toward the points' signed distance (relative to the tension)
  int reinitialize_every = 10;
  /// Told of phi at the start (iteration 0) and after every evolution step (1, 2, ...): a
  /// trace of the front.
  std::function<void(int iteration, const ScalarGrid& phi)> on_step;
};

struct LevelSetReport {
  size_t band_nodes = 0;      // nodes updated per step
  double cell = 0;            // grid spacing (model units)
  size_t enclosed_nodes = 0;  // grid nodes inside at the start
};

/// A closed mesh through the oriented points (unit normals pointing out). InputError for
/// fewer than 10 points. Cost: O(iterations * band nodes) plus a Poisson reconstruction at the
/// grid's resolution and O(n log n) for the distances.
HalfedgeMesh reconstruct_level_set(const std::vector<Vec3>& points,
                                   const std::vector<Vec3>& normals, const LevelSetParams& params,
                                   Progress& progress, LevelSetReport* report = nullptr);

}  // namespace polylab
