// Voxel-grid downsampling: one point per occupied cell of a regular grid, the average of the
// cell's points (normals averaged and renormalized, colours averaged), as in PCL's VoxelGrid.
#pragma once

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct VoxelDownsampleParams {
  double voxel_size = 0;  // cell edge length (model units), > 0
};

/// The downsampled cloud. O(n) expected (hashing). InputError for an empty cloud or a cell
/// size that would make more than 2^21 cells along an axis.
HalfedgeMesh voxel_downsample(const HalfedgeMesh& cloud, const VoxelDownsampleParams& params);

}  // namespace polylab
