// Implicit surface reconstruction with radial basis functions (Carr, Beatson, Cherrie,
// Mitchell, Fright, McCallum and Evans 2001): f(x) = sum_i w_i phi(|x - c_i|) + a + b.x with a
// polyharmonic kernel (r or r^3) interpolates 0 at the points and +-eps at off-surface points
// along the normals. Greedy centre reduction keeps the dense system small: fit a subset, add
// the constraints with the largest residuals, refit, until every residual is within the
// tolerance or the centre budget is spent. Large clouds, where one global fit would need
// too many centres for a dense solve, are covered by a partition of unity of small local fits
// (Ohtake et al. 2003, Tobor et al. 2004) instead. f is evaluated near the points and marching
// cubes gives the mesh.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class RbfKernel { Linear /* phi = r, biharmonic */, Cubic /* phi = r^3, triharmonic */ };

struct RbfParams {
  RbfKernel kernel = RbfKernel::Cubic;
  double tolerance = 0;    // largest residual accepted (model units); 0: 1e-3 of the diagonal
  int max_centres = 1500;  // budget of the greedy reduction (the dense solve is O(m^3))
  int resolution = 128;    // grid cells along the longest side for the isosurface
  /// Up to this many points one global fit (greedy); more: the partition of unity.
  int max_points_global = 2000;
};

struct RbfReport {
  size_t centres = 0;
  size_t constraints = 0;
  double max_residual = 0;  // over all constraints, model units
  int fits = 0;
  size_t local_fits = 0;  // partition of unity: the number of local fits (0: one global fit)
};

/// A mesh of the zero set of the fitted function near the oriented points (unit normals out).
/// InputError for fewer than 10 points or normals missing. Cost: O(fits * m^3 + n m).
HalfedgeMesh reconstruct_rbf(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                             const RbfParams& params, Progress& progress,
                             RbfReport* report = nullptr);

}  // namespace polylab
