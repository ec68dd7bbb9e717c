// As-rigid-as-possible flattening (Liu, Zhang, Xu, Gotsman and Gortler 2008, "A local/global
// approach to mesh parameterization"): alternately fit a rotation to each triangle's map
// (local step) and solve one prefactored Poisson system for the UVs (global step).
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct ArapParams {
  int iterations = 20;  // local/global rounds; each one lowers the energy
};

struct ArapReport {
  double energy_before = 0, energy_after = 0;  // sum of cot-weighted squared edge misfits
  int iterations = 0;
  std::vector<double> energy_per_iteration;  // after each local/global round (never rises)
};

/// UV per vertex of a disc (triangles, none degenerate: InputError otherwise), starting from
/// `initial` (one UV per vertex, e.g. from LSCM), which is first scaled to the surface's
/// area. One vertex is pinned; the cotangent Laplacian is factorized once (sparse Cholesky)
/// and each iteration costs O(n). The boundary is free; triangles may flip where the
/// initial map is far from rigid (the report's count in the distortion measures says so).
std::vector<Vec2> flatten_arap(const HalfedgeMesh& disc, std::vector<Vec2> initial,
                               const ArapParams& params, Progress& progress,
                               ArapReport* report = nullptr);

}  // namespace polylab
