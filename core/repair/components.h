// Keeping the largest connected component, or every component that is not tiny.
#pragma once

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct LargestComponentReport {
  size_t removed_components = 0;
  size_t removed_faces = 0;
  size_t removed_vertices = 0;
};

/// Deletes every connected component except the one with the most faces (ties: the one with the
/// lowest vertex index), and vertices without faces. O(n).
LargestComponentReport keep_largest_component(HalfedgeMesh& mesh);

/// Deletes the components whose area is below `min_area_ratio` times the largest one's (the
/// blobs and bubbles a reconstruction leaves where it has no data), and vertices without
/// faces. 0 keeps everything. O(n).
LargestComponentReport remove_small_components(HalfedgeMesh& mesh, double min_area_ratio);

}  // namespace polylab
