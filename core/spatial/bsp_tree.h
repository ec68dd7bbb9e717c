// A binary space partitioning tree over triangles (Fuchs, Kedem and Naylor 1980, "On visible
// surface generation by a priori tree structures"; Baerentzen et al. 2012, ch. 12). Each inner
// node cuts its cell of space in two by a plane: the supporting plane of one of its triangles
// (an autopartition) or a plane across an axis at the centroids' median, whichever
// scores best by Thibault and Naylor's 1987 count (triangles cut, weighted, plus the two sides'
// imbalance), so a convex part, which no triangle plane divides, still splits. Triangles in the
// plane stay at the node; a triangle the plane cuts goes to both sides whole, not split into
// fragments, so a cell may hold a triangle that passes only near it (and, rarely, a plane may
// then miss its cell). Answers ray casts front to back and point location; the planes clipped
// to their cells are drawn.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct BspTreeParams {
  size_t leaf_size = 8;    // a node with more triangles is split
  size_t max_depth = 32;   // nodes this deep are not split
  size_t candidates = 16;  // triangle planes tried per node (and three axis planes)
};

class BspTree {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;
  static constexpr size_t kMaxDepth = 64;
  struct Node {
    Vec3 normal = Vec3::UnitX();  // inner nodes: the plane normal . x = offset, front where >
    double offset = 0;
    uint32_t front = kNone, back = kNone;  // children; kNone for a leaf
    uint32_t first = 0, count = 0;  // the node's triangles in items(): a leaf's, or in the plane
    uint32_t depth = 0;
    bool leaf() const { return front == kNone; }
  };
  struct Stats {
    size_t nodes = 0, leaves = 0, depth = 0, max_leaf_size = 0;
    double mean_leaf_size = 0;
    size_t references = 0;  // triangles held by leaves and planes: more than the triangles
                            // where planes cut them
  };

  /// The triangles of a mesh (polygons fan-triangulated). Throws InputError when a position
  /// is not finite.
  BspTree(const HalfedgeMesh& mesh, const BspTreeParams& params);

  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<uint32_t>& items() const { return items_; }
  const std::vector<std::array<Vec3, 3>>& triangles() const { return triangles_; }
  Stats stats() const;

  struct Hit {
    double t = std::numeric_limits<double>::infinity();
    uint32_t triangle = kNone;
  };
  /// The first triangle origin + t * direction meets (t > 0; the lower index on a tie),
  /// visiting cells front to back and stopping once the hit is nearer than the next cell.
  /// `visited` (if given) receives the nodes opened, in order.
  Hit raycast(const Vec3& origin, const Vec3& direction,
              std::vector<uint32_t>* visited = nullptr) const;
  /// The leaf whose cell holds p (the front one for a point on a plane).
  uint32_t locate(const Vec3& p) const;
  /// Each inner node's plane clipped to its cell (the root cell being the triangles' box, a
  /// little enlarged): a convex polygon, corners in order; empty for a leaf or a plane that
  /// misses its cell.
  std::vector<std::vector<Vec3>> plane_polygons() const;

 private:
  void split(uint32_t node, std::vector<uint32_t>& triangles, const BspTreeParams& params);

  std::vector<std::array<Vec3, 3>> triangles_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> items_;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
  double coplanar_ = 0;  // how near a plane a corner counts as in it
};

}  // namespace polylab
