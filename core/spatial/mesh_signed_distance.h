// Signed distance to a closed triangle mesh by angle-weighted pseudonormals (Baerentzen and
// Aanaes 2005, "Signed distance computation using the angle weighted pseudonormal"): the sign
// of (p - c) . n at the closest point c, with n the face normal inside a face, the sum of the
// two face normals on an edge, and the angle-weighted vertex normal at a vertex, is exact for a
// watertight, consistently oriented mesh, however thin its parts; point-based estimates
// (tangent planes of nearby samples) mix both sides of a thin sheet.
#pragma once

#include <array>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

class MeshSignedDistance {
 public:
  /// The mesh must be made of triangles (polygons are refused), closed and oriented outward.
  /// O(n log n).
  explicit MeshSignedDistance(const HalfedgeMesh& mesh);

  /// Negative inside. Within `max_distance` only: farther points get NaN (the search stops
  /// early). O(log n) expected.
  double operator()(const Vec3& p, double max_distance) const;

 private:
  TriangleBvh bvh_;
  std::vector<std::array<uint32_t, 3>> corners_;   // per BVH triangle: its vertices
  std::vector<std::array<Vec3, 3>> edge_normals_;  // per triangle: edges (0 1), (1 2), (2 0)
  std::vector<Vec3> face_normals_;                 // per triangle
  std::vector<Vec3> vertex_normals_;               // per vertex, angle-weighted
};

}  // namespace polylab
