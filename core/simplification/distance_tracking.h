// The distance between a surface being simplified and the surface it started as, kept up to
// date collapse by collapse, as in Klein, Liebich and Strasser, "Mesh reduction with error
// control" (1996). The quadric error bounds how far vertices move from the planes of the faces
// merged into them, not how far the faces between the vertices end up: a coarse result can cut
// off a thin part or bridge a groove without the quadric seeing it.
#pragma once

#include <array>
#include <vector>

#include "core/mesh/halfedge_mesh.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

class DistanceTracker {
 public:
  /// Starts from `original`, the mesh the simplifier works on, before its first collapse.
  /// Keeps its own copy of the geometry. O(n log n).
  explicit DistanceTracker(const HalfedgeMesh& original);

  /// Sets up the candidate collapse of h with its remaining vertex moved to x: the faces it
  /// changes (with the two it deletes) and their new corners. The collapse must pass the link
  /// condition.
  void prepare(const HalfedgeMesh& mesh, HalfedgeId h, const Vec3& x);
  /// From the original to the candidate: every original vertex, edge midpoint and face
  /// centroid belongs to one face of the current mesh; those of the changed faces are
  /// measured to the nearest new face. Returns the largest distance, or as soon as it exceeds
  /// `limit`, a value above it.
  double from_original(double limit);
  /// From the candidate to the original: 13 samples on each new face, through a BVH of the
  /// original. Returns the largest distance (at least `at_least`), or as soon as it exceeds
  /// `limit`, a value above it.
  double to_original(double at_least, double limit) const;
  /// Gives the points of the changed faces to their nearest new faces. Call right after the
  /// collapse of the candidate, when from_original measured it to the end (not stopped by its
  /// limit); otherwise the points stay where they were, and their distances are unknown.
  void commit();

 private:
  static constexpr uint32_t kNone = UINT32_MAX;
  static constexpr size_t kNoFace = SIZE_MAX;
  TriangleBvh original_;
  std::vector<Vec3> points_;
  std::vector<uint32_t> next_point_;   // per point: the next point of the same face
  std::vector<uint32_t> first_point_;  // per face: its first point (kNone: none)
  // The candidate: the faces it changes, the new faces' corners, and the face each point of
  // the changed faces goes to.
  std::vector<FaceId> changed_;
  std::vector<size_t> new_of_changed_;  // per changed face: its index among the new faces
  std::vector<FaceId> new_faces_;
  std::vector<std::array<Vec3, 3>> new_triangles_;
  std::vector<std::pair<uint32_t, FaceId>> moves_;
  std::vector<std::pair<Vec3, double>> spheres_;  // per new face: centre and radius
  bool measured_ = false;
};

}  // namespace polylab
