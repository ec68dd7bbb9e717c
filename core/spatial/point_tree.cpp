#include "core/spatial/point_tree.h"

#include <algorithm>
#include <numeric>
#include <string>

namespace polylab {

double box_squared_distance(const Vec3& lo, const Vec3& hi, const Vec3& q) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double below = lo[k] - q[k], above = q[k] - hi[k];
    const double d = below > 0 ? below : (above > 0 ? above : 0);
    d2 += d * d;
  }
  return d2;
}

PointTree::PointTree(std::vector<Vec3> points, const PointTreeParams& params)
    : points_(std::move(points)) {
  if (params.leaf_size == 0) throw InputError("a tree's leaf size must be at least 1");
  for (size_t i = 0; i < points_.size(); ++i)
    if (!points_[i].allFinite())
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not a number");
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  Node root;
  root.count = uint32_t(points_.size());
  if (!points_.empty()) {
    root.lo = root.hi = points_[0];
    for (const Vec3& p : points_) root.lo = root.lo.cwiseMin(p), root.hi = root.hi.cwiseMax(p);
  } else {
    root.lo = root.hi = Vec3::Zero();
  }
  if (params.kind == PointTreeKind::Octree) {  // a cube
    const Vec3 size = root.hi - root.lo;
    root.hi = root.lo + Vec3::Constant(std::max({size.x(), size.y(), size.z()}));
  }
  nodes_.push_back(root);
  // Breadth first, so a level's nodes are together and the app draws the tree level by level.
  for (uint32_t node = 0; node < nodes_.size(); ++node) {
    if (nodes_[node].count <= params.leaf_size || nodes_[node].depth >= params.max_depth) continue;
    if (params.kind == PointTreeKind::KdTree)
      split_kd(node, params);
    else
      split_octree(node, params);
  }
  in_order_.reserve(order_.size());
  for (uint32_t i : order_) in_order_.push_back(points_[i]);
}

void PointTree::split_kd(uint32_t node, const PointTreeParams&) {
  const Node n = nodes_[node];
  const Vec3 size = n.hi - n.lo;
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (size[k] > size[axis]) axis = k;
  // The median point along the axis, ties by index: the halves differ by one point at most.
  const auto begin = order_.begin() + n.first, end = begin + n.count;
  const auto mid = begin + n.count / 2;
  std::nth_element(begin, mid, end, [&](uint32_t a, uint32_t b) {
    const double pa = points_[a][axis], pb = points_[b][axis];
    return pa != pb ? pa < pb : a < b;
  });
  const double split = points_[*mid][axis];
  Node left = n, right = n;
  left.count = n.count / 2;
  right.first = n.first + left.count;
  right.count = n.count - left.count;
  left.hi[axis] = split;
  right.lo[axis] = split;
  left.depth = right.depth = n.depth + 1;
  left.first_child = right.first_child = kNone;
  left.children = right.children = 0;
  nodes_[node].first_child = uint32_t(nodes_.size());
  nodes_[node].children = 2;
  nodes_.push_back(left);
  nodes_.push_back(right);
}

void PointTree::split_octree(uint32_t node, const PointTreeParams&) {
  const Node n = nodes_[node];
  const Vec3 centre = (n.lo + n.hi) / 2;
  auto octant = [&](uint32_t i) {
    const Vec3& p = points_[i];
    return (p.x() >= centre.x() ? 1 : 0) | (p.y() >= centre.y() ? 2 : 0) |
           (p.z() >= centre.z() ? 4 : 0);
  };
  // A counting sort by octant keeps each octant's points in index order.
  uint32_t counts[8] = {};
  for (uint32_t k = n.first; k < n.first + n.count; ++k) ++counts[octant(order_[k])];
  uint32_t start[8];
  start[0] = n.first;
  for (int c = 1; c < 8; ++c) start[c] = start[c - 1] + counts[c - 1];
  std::vector<uint32_t> sorted(n.count);
  uint32_t next[8];
  std::copy(start, start + 8, next);
  for (uint32_t k = n.first; k < n.first + n.count; ++k) {
    const uint32_t i = order_[k];
    sorted[next[octant(i)]++ - n.first] = i;
  }
  std::copy(sorted.begin(), sorted.end(), order_.begin() + n.first);
  nodes_[node].first_child = uint32_t(nodes_.size());
  nodes_[node].children = 8;
  for (int c = 0; c < 8; ++c) {
    Node child;
    for (int k = 0; k < 3; ++k) {
      const bool upper = (c >> k) & 1;
      child.lo[k] = upper ? centre[k] : n.lo[k];
      child.hi[k] = upper ? n.hi[k] : centre[k];
    }
    child.first = start[c];
    child.count = counts[c];
    child.depth = n.depth + 1;
    nodes_.push_back(child);
  }
}

TreeStats PointTree::stats() const {
  TreeStats s;
  s.nodes = nodes_.size();
  size_t filled = 0, points = 0;
  for (const Node& n : nodes_) {
    if (n.first_child != kNone) continue;
    ++s.leaves;
    s.depth = std::max<size_t>(s.depth, n.depth);
    s.max_leaf_size = std::max<size_t>(s.max_leaf_size, n.count);
    if (n.count == 0) {
      ++s.empty_leaves;
    } else {
      ++filled;
      points += n.count;
    }
  }
  s.mean_leaf_size = filled ? double(points) / double(filled) : 0;
  return s;
}

std::vector<uint32_t> PointTree::knn(const Vec3& q, size_t k,
                                     std::vector<uint32_t>* visited) const {
  // The best so far, nearest first: (squared distance, index).
  std::vector<std::pair<double, uint32_t>> best;
  if (k == 0 || points_.empty()) return {};
  auto worst = [&] { return best.size() < k ? INFINITY : best.back().first; };
  std::vector<std::pair<double, uint32_t>> stack;  // (box distance, node)
  stack.reserve(64);
  stack.emplace_back(0.0, 0u);
  while (!stack.empty()) {
    const auto [box_d2, node] = stack.back();
    stack.pop_back();
    if (box_d2 > worst()) continue;  // strictly: a tie may still win by its index
    if (visited) visited->push_back(node);
    const Node& n = nodes_[node];
    if (n.first_child == kNone) {
      for (uint32_t j = n.first; j < n.first + n.count; ++j) {
        const std::pair<double, uint32_t> candidate{(in_order_[j] - q).squaredNorm(), order_[j]};
        if (best.size() == k && !(candidate < best.back())) continue;
        best.insert(std::upper_bound(best.begin(), best.end(), candidate), candidate);
        if (best.size() > k) best.pop_back();
      }
      continue;
    }
    // Children onto the stack farthest first, so the nearest is opened next; those beyond
    // the k-th best so far are not worth a place.
    std::pair<double, uint32_t> children[8];
    uint32_t open = 0;
    for (uint32_t c = 0; c < n.children; ++c) {
      const Node& child = nodes_[n.first_child + c];
      if (child.count == 0) continue;
      const double d2 = box_squared_distance(child.lo, child.hi, q);
      if (d2 <= worst()) children[open++] = {d2, n.first_child + c};
    }
    // Farthest first (an insertion sort: eight at most).
    for (uint32_t a = 1; a < open; ++a)
      for (uint32_t b = a; b > 0 && children[b - 1] < children[b]; --b)
        std::swap(children[b - 1], children[b]);
    stack.insert(stack.end(), children, children + open);
  }
  std::vector<uint32_t> out;
  for (const auto& [d2, i] : best) out.push_back(i);
  return out;
}

std::vector<uint32_t> PointTree::within(const Vec3& q, double radius,
                                        std::vector<uint32_t>* visited) const {
  std::vector<uint32_t> out;
  if (points_.empty() || !(radius >= 0)) return out;
  const double r2 = radius * radius;
  std::vector<uint32_t> stack{0};
  while (!stack.empty()) {
    const uint32_t node = stack.back();
    stack.pop_back();
    const Node& n = nodes_[node];
    if (n.count == 0 || box_squared_distance(n.lo, n.hi, q) > r2) continue;
    if (visited) visited->push_back(node);
    if (n.first_child == kNone) {
      for (uint32_t j = n.first; j < n.first + n.count; ++j)
        if ((in_order_[j] - q).squaredNorm() <= r2) out.push_back(order_[j]);
    } else {
      for (uint32_t c = n.children; c-- > 0;) stack.push_back(n.first_child + c);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace polylab
