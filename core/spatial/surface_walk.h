// Closest points on a triangle mesh by descent from a nearby triangle: from the triangle a
// point was last projected onto, step to the neighbour across the edge, or around the corner,
// where the closest point lies, while the distance falls. A point moved a little along the
// surface settles in a few triangle tests, with no tree to search; it finds the nearest sheet
// the walk can reach (a local minimum of the distance), which for a point moved along the
// surface is the sheet it came from. A remesher's projections use it, with a BVH as fallback.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/closest_point.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

class SurfaceWalk {
 public:
  /// Copies the triangles of a triangle mesh and their adjacency, so the mesh may change
  /// afterwards; triangle i is face i, so the mesh must have no deleted faces (logic_error).
  /// O(n).
  explicit SurfaceWalk(const HalfedgeMesh& mesh);

  struct Hit {
    Vec3 point = Vec3::Zero();
    double distance2 = 0;  // squared distance from the query
    uint32_t triangle = UINT32_MAX;
    bool converged = false;  // false: the step bound ran out, the point is not a local minimum
  };

  /// The closest point of the triangles reachable by descent from `start`: a point where no
  /// neighbouring triangle (across the edge or around the corner it lies on) is strictly
  /// nearer. Ties go to the lower triangle index, so the result does not depend on the
  /// platform. At most `max_steps` moves.
  Hit closest_from(const Vec3& p, uint32_t start, int max_steps = 32) const;

  /// A triangle at the mesh's vertex v (by its index when the walk was built), or UINT32_MAX
  /// for an isolated vertex: the start for a point at that vertex.
  uint32_t triangle_at(uint32_t vertex) const {
    return fan_start_[vertex] < fan_start_[vertex + 1] ? fan_[fan_start_[vertex]] : UINT32_MAX;
  }
  size_t size() const { return corners_.size(); }

 private:
  double distance2(uint32_t triangle, const Vec3& p, Vec3& closest, TriangleFeature& f) const;

  std::vector<std::array<Vec3, 3>> points_;       // per triangle, its corners' positions
  std::vector<std::array<uint32_t, 3>> corners_;  // vertex indices a, b, c
  std::vector<std::array<uint32_t, 3>> across_;   // neighbours across ab, bc, ca (or none)
  std::vector<uint32_t> fan_start_, fan_;         // the triangles at each vertex (CSR)
};

}  // namespace polylab
