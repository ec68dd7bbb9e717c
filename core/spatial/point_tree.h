// Trees over points that a user can see and query (Bærentzen et al. 2012, Guide to
// Computational Geometry Processing, ch. 12): the k-d tree (Bentley 1975), split at the median
// along the longest side of each node's box, and the octree, each cube split in eight at its
// centre. Both keep their nodes' boxes, so the app draws them level by level, and both answer
// the k nearest points and the points within a radius by one search: nodes nearest the query
// first, pruned by their boxes' distance; the nodes a query visits can be kept, to show how
// little of the tree it touches. (The algorithms that only need neighbours use nanoflann's
// tree, PointKdTree.) Results break ties by index, so they are the same everywhere.
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class PointTreeKind { KdTree, Octree };

struct PointTreeParams {
  PointTreeKind kind = PointTreeKind::KdTree;
  /// A node with more points is split (unless at max_depth).
  size_t leaf_size = 16;
  size_t max_depth = 32;
};

/// What a built tree looks like: counts that tell a balanced tree from a degenerate one.
struct TreeStats {
  size_t nodes = 0, leaves = 0, empty_leaves = 0;
  size_t depth = 0;  // of the deepest leaf; the root is at 0
  size_t max_leaf_size = 0;
  double mean_leaf_size = 0;  // over non-empty leaves
};

class PointTree {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;
  struct Node {
    Vec3 lo, hi;                    // the node's box (the octree's cubes, the k-d tree's cells)
    uint32_t first = 0, count = 0;  // its points: order()[first, first + count)
    uint32_t first_child = kNone;   // children are contiguous; kNone for a leaf
    uint32_t children = 0;
    uint32_t depth = 0;
  };

  /// O(n log n). InputError for coordinates that are not numbers or a leaf size of 0.
  PointTree(std::vector<Vec3> points, const PointTreeParams& params);

  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<Node>& nodes() const { return nodes_; }
  /// Point indices, each node's a contiguous range.
  const std::vector<uint32_t>& order() const { return order_; }
  TreeStats stats() const;

  /// The k nearest points to q, nearest first (ties by index); `visited`, if given, gets the
  /// nodes the search opened.
  std::vector<uint32_t> knn(const Vec3& q, size_t k,
                            std::vector<uint32_t>* visited = nullptr) const;
  /// The points within `radius` of q (distance <= radius), by index.
  std::vector<uint32_t> within(const Vec3& q, double radius,
                               std::vector<uint32_t>* visited = nullptr) const;

 private:
  void split_kd(uint32_t node, const PointTreeParams& params);
  void split_octree(uint32_t node, const PointTreeParams& params);

  std::vector<Vec3> points_;
  std::vector<uint32_t> order_;
  std::vector<Vec3> in_order_;  // points_ in order_: a leaf's points side by side in memory
  std::vector<Node> nodes_;
};

/// The squared distance from q to the box [lo, hi] (0 inside), in one order of operations.
double box_squared_distance(const Vec3& lo, const Vec3& hi, const Vec3& q);

}  // namespace polylab
