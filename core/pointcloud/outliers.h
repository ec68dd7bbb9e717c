// Outlier removal for scans (Rusu et al. 2008, as in PCL and Open3D): statistical (a point
// whose mean distance to its k nearest neighbours is more than std_ratio standard deviations
// above the cloud's mean of that distance) or radius (fewer than min_neighbors points within a
// radius).
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class OutlierMethod { Statistical, Radius };

struct OutlierParams {
  OutlierMethod method = OutlierMethod::Statistical;
  int k = 16;              // statistical: neighbours per point
  double std_ratio = 2.0;  // statistical: threshold in standard deviations
  double radius = 0;       // radius: search radius (model units), > 0
  int min_neighbors = 4;   // radius: fewer neighbours than this is an outlier
};

/// For each vertex (indexed by VertexId), 1 if it is kept. O(n k log n).
std::vector<char> find_inliers(const HalfedgeMesh& cloud, const OutlierParams& params,
                               Progress& progress);

}  // namespace polylab
