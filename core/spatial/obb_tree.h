// A tree of oriented bounding boxes over triangles (Gottschalk, Lin and Manocha 1996,
// "OBBTree: a hierarchical structure for rapid interference detection"; Bærentzen et al.
// 2012, ch. 12): each node's box is aligned with the principal axes of its triangles' corners,
// so it hugs a slanted or thin part far tighter than an axis-aligned box; the node splits its
// triangles across the box's longest axis at their centroids' mean. Answers the closest
// point, pruning by the distance to the boxes; for showing, and comparing with the AABB tree.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct ObbTreeParams {
  size_t leaf_size = 8;  // triangles
  size_t max_depth = 40;
};

class ObbTree {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;
  struct Node {
    Vec3 centre = Vec3::Zero();
    std::array<Vec3, 3> axis{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};  // orthonormal
    Vec3 half = Vec3::Zero();  // half extents along the axes
    uint32_t first = 0, count = 0;
    uint32_t left = kNone;  // the right child is left + 1; kNone for a leaf
    uint32_t depth = 0;
  };

  /// The triangles of a mesh (polygons fan-triangulated). O(n log n).
  ObbTree(const HalfedgeMesh& mesh, const ObbTreeParams& params);

  const std::vector<Node>& nodes() const { return nodes_; }
  size_t size() const { return triangles_.size(); }
  /// The closest point of the surface to p, and its distance.
  Vec3 closest(const Vec3& p, double* distance = nullptr) const;

 private:
  void split(uint32_t node, const ObbTreeParams& params);
  void fit(Node& node) const;

  std::vector<std::array<Vec3, 3>> triangles_;
  std::vector<Node> nodes_;
};

/// The squared distance from p to an oriented box.
double obb_squared_distance(const ObbTree::Node& box, const Vec3& p);

}  // namespace polylab
