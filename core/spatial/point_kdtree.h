// Nearest-neighbour search over a fixed set of 3D points: a k-d tree (nanoflann, kept out of
// this header) built once, queried for the k nearest points or for all points within a
// radius. Every algorithm that needs point neighbours goes through this class.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

class PointKdTree {
 public:
  /// Builds the tree over `points` (copied). O(n log n).
  explicit PointKdTree(std::vector<Vec3> points);
  ~PointKdTree();
  PointKdTree(PointKdTree&&) noexcept;
  PointKdTree& operator=(PointKdTree&&) noexcept;

  size_t size() const;
  const std::vector<Vec3>& points() const;
  /// The point indices in the order of the tree's leaves (nearby points together): querying
  /// every point in this order touches memory coherently, several times faster than in
  /// the input's order on large sets.
  const std::vector<uint32_t>& leaf_order() const;

  /// The k nearest points to q (fewer if the set is smaller), nearest first: their indices
  /// and squared distances. Returns how many were found.
  size_t knn(const Vec3& q, size_t k, uint32_t* indices, double* squared_distances) const;
  /// Convenience: the indices only.
  std::vector<uint32_t> knn(const Vec3& q, size_t k) const;
  /// The nearest point's index and squared distance (the set must not be empty).
  uint32_t nearest(const Vec3& q, double* squared_distance = nullptr) const;
  /// The same, with point `hint`'s distance as the bound from the start: only closer points
  /// are looked for, so a hint at or near the answer (last iteration's, in ICP) prunes most of
  /// the search. The answer is nearest()'s, but for a tie between equally near points, where
  /// the hint wins.
  uint32_t nearest(const Vec3& q, uint32_t hint, double* squared_distance) const;
  /// Every point within `radius` of q (unsorted), as indices; squared distances appended to
  /// `squared_distances` when given.
  void radius(const Vec3& q, double radius, std::vector<uint32_t>& indices,
              std::vector<double>* squared_distances = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The k nearest neighbours of every point of the set itself (excluding the point), k per
/// point in one flat array (fewer points than k+1: padded by repeating the last neighbour).
/// O(n k log n). Reports to `progress` (and can be cancelled there) when one is given.
std::vector<uint32_t> self_knn(const PointKdTree& tree, size_t k, Progress* progress = nullptr);

}  // namespace polylab
