#include "core/spatial/obb_tree.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/best_fit_plane.h"
#include "core/geometry/closest_point.h"
#include "core/mesh/measures.h"

namespace polylab {

double obb_squared_distance(const ObbTree::Node& box, const Vec3& p) {
  const Vec3 d = p - box.centre;
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double outside = std::abs(d.dot(box.axis[size_t(k)])) - box.half[k];
    if (outside > 0) d2 += outside * outside;
  }
  return d2;
}

ObbTree::ObbTree(const HalfedgeMesh& mesh, const ObbTreeParams& params) {
  for (FaceId f : mesh.faces()) {
    std::vector<Vec3> corner;
    for (VertexId v : mesh.vertices(f)) corner.push_back(mesh.position(v));
    for (size_t k = 1; k + 1 < corner.size(); ++k)
      triangles_.push_back({corner[0], corner[k], corner[k + 1]});
  }
  Node root;
  root.count = uint32_t(triangles_.size());
  fit(root);
  nodes_.push_back(root);
  for (uint32_t node = 0; node < nodes_.size(); ++node)  // breadth first: shallowest first
    if (nodes_[node].count > params.leaf_size && nodes_[node].depth < params.max_depth)
      split(node, params);
}

// The box along the principal axes of the node's corners, just holding them.
void ObbTree::fit(Node& node) const {
  if (node.count == 0) return;
  std::vector<Vec3> corners;
  for (uint32_t t = node.first; t < node.first + node.count; ++t)
    for (const Vec3& c : triangles_[t]) corners.push_back(c);
  const PlaneFrame frame = best_fit_plane(corners);
  node.axis = {frame.u, frame.v, frame.normal};
  Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
  for (const Vec3& c : corners)
    for (int k = 0; k < 3; ++k) {
      const double s = c.dot(node.axis[size_t(k)]);
      lo[k] = std::min(lo[k], s);
      hi[k] = std::max(hi[k], s);
    }
  // A hair larger than the corners need: the centre below is rounded, and a box must never be
  // farther from a point than its triangles are.
  const double scale = std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff());
  node.half = (hi - lo) / 2 + Vec3::Constant(1e-12 * scale);
  const Vec3 mid = (hi + lo) / 2;
  node.centre = mid.x() * node.axis[0] + mid.y() * node.axis[1] + mid.z() * node.axis[2];
}

void ObbTree::split(uint32_t node, const ObbTreeParams&) {
  const Node n = nodes_[node];
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (n.half[k] > n.half[axis]) axis = k;
  const Vec3 direction = n.axis[size_t(axis)];
  // Across the longest axis at the centroids' mean; a side left empty: at the median (ties by
  // position in the list, so every library builds the same tree).
  double mean = 0;
  for (uint32_t t = n.first; t < n.first + n.count; ++t)
    mean += triangle_centroid(triangles_[t]).dot(direction);
  mean /= n.count;
  const auto begin = triangles_.begin() + n.first, end = begin + n.count;
  auto mid = std::stable_partition(begin, end, [&](const std::array<Vec3, 3>& t) {
    return triangle_centroid(t).dot(direction) < mean;
  });
  if (mid == begin || mid == end) {
    mid = begin + n.count / 2;
    std::stable_sort(begin, end, [&](const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
      return triangle_centroid(a).dot(direction) < triangle_centroid(b).dot(direction);
    });
  }
  Node left, right;
  left.first = n.first;
  left.count = uint32_t(mid - begin);
  right.first = n.first + left.count;
  right.count = n.count - left.count;
  left.depth = right.depth = n.depth + 1;
  fit(left);
  fit(right);
  nodes_[node].left = uint32_t(nodes_.size());
  nodes_.push_back(left);
  nodes_.push_back(right);
}

Vec3 ObbTree::closest(const Vec3& p, double* distance) const {
  double best2 = INFINITY;
  Vec3 best = p;
  std::vector<std::pair<double, uint32_t>> stack;
  if (!triangles_.empty()) stack.emplace_back(obb_squared_distance(nodes_[0], p), 0u);
  while (!stack.empty()) {
    const auto [box2, node] = stack.back();
    stack.pop_back();
    if (box2 >= best2) continue;
    const Node& n = nodes_[node];
    if (n.left == kNone) {
      for (uint32_t t = n.first; t < n.first + n.count; ++t) {
        const Vec3 c =
            closest_point_on_triangle(p, triangles_[t][0], triangles_[t][1], triangles_[t][2]);
        const Vec3 e = c - p;
        const double d2 = e.squaredNorm();
        if (d2 < best2) best2 = d2, best = c;
      }
      continue;
    }
    const double l = obb_squared_distance(nodes_[n.left], p),
                 r = obb_squared_distance(nodes_[n.left + 1], p);
    // The nearer child opened first: pushed last.
    if (l < r) {
      stack.emplace_back(r, n.left + 1);
      stack.emplace_back(l, n.left);
    } else {
      stack.emplace_back(l, n.left);
      stack.emplace_back(r, n.left + 1);
    }
  }
  if (distance) *distance = std::sqrt(best2);
  return best;
}

}  // namespace polylab
