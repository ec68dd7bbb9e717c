#include "core/spatial/bsp_tree.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/geometry/ray_triangle.h"
#include "core/mesh/measures.h"

namespace polylab {

namespace {

// A cut through a triangle costs this many units of imbalance (Thibault and Naylor's weight:
// higher makes fewer references and deeper trees).
constexpr size_t kCutWeight = 4;
// Candidate planes are scored on at most this many of the node's triangles, evenly spread.
constexpr size_t kScoreSample = 1024;

enum class Side { Front, Back, Both, InPlane };

struct Plane {
  Vec3 normal;
  double offset;
};

double signed_distance(const Plane& plane, const Vec3& p) {
  return plane.normal.dot(p) - plane.offset;
}

// A triangle with any part more than `coplanar` in front is in front, more than that behind
// is behind (so both when the plane cuts it), so a ray search that skips a cell skips only
// triangles it cannot meet there but within rounding of the plane. Within `coplanar` of the
// plane at every corner it lies in the plane.
Side classify(const Plane& plane, const std::array<Vec3, 3>& triangle, double coplanar) {
  double lowest = INFINITY, highest = -INFINITY;
  for (const Vec3& c : triangle) {
    const double s = signed_distance(plane, c);
    lowest = std::min(lowest, s);
    highest = std::max(highest, s);
  }
  if (highest <= coplanar && lowest >= -coplanar) return Side::InPlane;
  if (lowest >= -coplanar) return Side::Front;
  if (highest <= coplanar) return Side::Back;
  return Side::Both;
}

// The part of a convex polygon where plane(x) >= 0 (Sutherland and Hodgman 1974).
std::vector<Vec3> clip(const std::vector<Vec3>& polygon, const Plane& keep) {
  std::vector<Vec3> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Vec3& a = polygon[i];
    const Vec3& b = polygon[(i + 1) % polygon.size()];
    const double sa = signed_distance(keep, a), sb = signed_distance(keep, b);
    if (sa >= 0) out.push_back(a);
    if ((sa >= 0) != (sb >= 0)) out.push_back(a + (b - a) * (sa / (sa - sb)));
  }
  return out;
}

}  // namespace

BspTree::BspTree(const HalfedgeMesh& mesh, const BspTreeParams& params) {
  if (params.max_depth > kMaxDepth)
    throw InputError("BSP tree: max_depth " + std::to_string(params.max_depth) + " is over " +
                     std::to_string(kMaxDepth));
  for (FaceId f : mesh.faces()) {
    std::vector<Vec3> corner;
    for (VertexId v : mesh.vertices(f)) {
      if (!mesh.position(v).allFinite())
        throw InputError("BSP tree: vertex " + std::to_string(v.idx()) + " is not finite");
      corner.push_back(mesh.position(v));
    }
    for (size_t k = 1; k + 1 < corner.size(); ++k)
      triangles_.push_back({corner[0], corner[k], corner[k + 1]});
  }
  lo_ = Vec3::Constant(INFINITY), hi_ = Vec3::Constant(-INFINITY);
  for (const auto& t : triangles_)
    for (const Vec3& c : t) lo_ = lo_.cwiseMin(c), hi_ = hi_.cwiseMax(c);
  if (triangles_.empty()) lo_ = hi_ = Vec3::Zero();
  const double diagonal = (hi_ - lo_).norm();
  coplanar_ = 1e-9 * diagonal;
  const Vec3 margin = Vec3::Constant(0.01 * diagonal + 1e-12);
  lo_ -= margin, hi_ += margin;
  std::vector<uint32_t> all(triangles_.size());
  for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  nodes_.push_back(Node{});
  split(0, all, params);
}

void BspTree::split(uint32_t node, std::vector<uint32_t>& triangles, const BspTreeParams& params) {
  const size_t n = triangles.size();
  const auto make_leaf = [&] {
    nodes_[node].first = uint32_t(items_.size());
    nodes_[node].count = uint32_t(n);
    items_.insert(items_.end(), triangles.begin(), triangles.end());
  };
  if (n <= params.leaf_size || nodes_[node].depth >= params.max_depth) return make_leaf();

  // Candidates: the planes of triangles spread through the node, and the median planes of
  // the centroids across the three axes.
  std::vector<Plane> candidates;
  const size_t tried = std::min(n, params.candidates);
  for (size_t c = 0; c < tried; ++c) {
    const auto& t = triangles_[triangles[c * n / tried]];
    const Vec3 normal = (t[1] - t[0]).cross(t[2] - t[0]);
    const double length = normal.norm();
    if (!(length > 0)) continue;
    candidates.push_back({normal / length, (normal / length).dot(t[0])});
  }
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (uint32_t t : triangles) {
    const Vec3 c = triangle_centroid(triangles_[t]);
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  }
  std::vector<double> along(n);
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t i = 0; i < n; ++i) along[i] = triangle_centroid(triangles_[triangles[i]])[axis];
    std::nth_element(along.begin(), along.begin() + long(n / 2), along.end());
    candidates.push_back({Vec3::Unit(axis), along[n / 2]});
  }

  // Score on a sample; the first best wins, so the choice does not depend on rounding order.
  const size_t sample = std::min(n, kScoreSample);
  size_t best = SIZE_MAX, best_score = SIZE_MAX;
  for (size_t c = 0; c < candidates.size(); ++c) {
    size_t front = 0, back = 0, both = 0;
    for (size_t s = 0; s < sample; ++s) {
      const Side side = classify(candidates[c], triangles_[triangles[s * n / sample]], coplanar_);
      front += side == Side::Front, back += side == Side::Back, both += side == Side::Both;
    }
    if (front + both == 0 || back + both == 0) continue;  // one side would get them all
    const size_t score = kCutWeight * both + (front > back ? front - back : back - front);
    if (score < best_score) best_score = score, best = c;
  }
  if (best == SIZE_MAX) return make_leaf();

  const Plane plane = candidates[best];
  std::vector<uint32_t> front, back, in_plane;
  for (uint32_t t : triangles) {
    const Side side = classify(plane, triangles_[t], coplanar_);
    if (side == Side::InPlane) in_plane.push_back(t);
    if (side == Side::Front || side == Side::Both) front.push_back(t);
    if (side == Side::Back || side == Side::Both) back.push_back(t);
  }
  // No progress, or cuts through most of the triangles: the node stays whole.
  if (front.size() == n || back.size() == n || 2 * (front.size() + back.size()) > 3 * n)
    return make_leaf();
  triangles.clear();
  triangles.shrink_to_fit();
  Node& inner = nodes_[node];
  inner.normal = plane.normal;
  inner.offset = plane.offset;
  inner.first = uint32_t(items_.size());
  inner.count = uint32_t(in_plane.size());
  items_.insert(items_.end(), in_plane.begin(), in_plane.end());
  const uint32_t depth = inner.depth + 1;
  for (std::vector<uint32_t>* side : {&front, &back}) {
    const uint32_t child = uint32_t(nodes_.size());
    Node c;
    c.depth = depth;
    nodes_.push_back(c);
    if (side == &front)
      nodes_[node].front = child;
    else
      nodes_[node].back = child;
    split(child, *side, params);
  }
}

BspTree::Stats BspTree::stats() const {
  Stats s;
  s.nodes = nodes_.size();
  size_t in_leaves = 0;
  for (const Node& n : nodes_) {
    s.depth = std::max<size_t>(s.depth, n.depth);
    s.references += n.count;
    if (!n.leaf()) continue;
    ++s.leaves;
    in_leaves += n.count;
    s.max_leaf_size = std::max<size_t>(s.max_leaf_size, n.count);
  }
  s.mean_leaf_size = s.leaves > 0 ? double(in_leaves) / double(s.leaves) : 0;
  return s;
}

BspTree::Hit BspTree::raycast(const Vec3& origin, const Vec3& direction,
                              std::vector<uint32_t>* visited) const {
  Hit best;
  struct Entry {
    uint32_t node;
    double t0, t1;  // the stretch of the ray inside the node's cell
  };
  // Each step pops one and pushes at most two, one level down: depth + 2 entries suffice.
  Entry stack[kMaxDepth + 2];
  int top = 0;
  // Only the stretch inside the root box (slabs test) can meet a triangle.
  double enter = 0, leave = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (direction[k] == 0) {
      if (origin[k] < lo_[k] || origin[k] > hi_[k]) return best;
      continue;
    }
    double a = (lo_[k] - origin[k]) / direction[k], b = (hi_[k] - origin[k]) / direction[k];
    if (a > b) std::swap(a, b);
    enter = std::max(enter, a), leave = std::min(leave, b);
  }
  if (!triangles_.empty() && enter <= leave) stack[top++] = {0, enter, leave};
  while (top > 0) {
    const Entry e = stack[--top];
    if (best.t < e.t0) continue;  // the hit is nearer than this cell: nothing here beats it
    if (visited) visited->push_back(e.node);
    const Node& n = nodes_[e.node];
    for (uint32_t i = n.first; i < n.first + n.count; ++i) {
      const uint32_t t = items_[i];
      const double hit =
          ray_triangle(origin, direction, triangles_[t][0], triangles_[t][1], triangles_[t][2]);
      if (hit < best.t || (hit == best.t && t < best.triangle)) best = {hit, t};
    }
    if (n.leaf()) continue;
    const double start = n.normal.dot(origin) - n.offset;
    const double rate = n.normal.dot(direction);
    // The side the ray starts in (on the plane: the side it moves into).
    const bool starts_front = start > 0 || (start == 0 && rate >= 0);
    const uint32_t near = starts_front ? n.front : n.back, far = starts_front ? n.back : n.front;
    const double crossing = rate != 0 ? -start / rate : INFINITY;
    if (!(crossing > e.t0)) {
      // Crossed before this stretch (or at its start): all of it is on the side moved into.
      stack[top++] = {rate > 0 ? n.front : n.back, e.t0, e.t1};
    } else if (crossing >= e.t1) {
      stack[top++] = {near, e.t0, e.t1};
    } else {
      stack[top++] = {far, crossing, e.t1};  // popped after the near side
      stack[top++] = {near, e.t0, crossing};
    }
  }
  return best;
}

uint32_t BspTree::locate(const Vec3& p) const {
  uint32_t node = 0;
  while (!nodes_[node].leaf()) {
    const Node& n = nodes_[node];
    node = n.normal.dot(p) - n.offset >= 0 ? n.front : n.back;
  }
  return node;
}

std::vector<std::vector<Vec3>> BspTree::plane_polygons() const {
  std::vector<std::vector<Vec3>> polygons(nodes_.size());
  const Vec3 centre = (lo_ + hi_) / 2;
  const double reach = (hi_ - lo_).norm();
  std::vector<Plane> cell;  // the root box's six faces, then the path's half spaces
  for (int k = 0; k < 3; ++k) {
    cell.push_back({Vec3::Unit(k), lo_[k]});
    cell.push_back({-Vec3::Unit(k), -hi_[k]});
  }
  // Depth first, the cell's half spaces pushed on the way down and popped on the way up.
  struct Visit {
    uint32_t node;
    size_t cell_size;  // the half spaces above the node
    Plane half_space;
  };
  std::vector<Visit> stack{{0, cell.size(), cell.back()}};
  while (!stack.empty()) {
    const Visit v = stack.back();
    stack.pop_back();
    cell.resize(v.cell_size);
    if (v.node != 0) cell.back() = v.half_space;
    const Node& n = nodes_[v.node];
    if (n.leaf()) continue;
    // A square on the plane larger than the root box, cut down to the cell.
    const Vec3 foot = centre - n.normal * (n.normal.dot(centre) - n.offset);
    const Vec3 u = n.normal.unitOrthogonal() * reach, w = n.normal.cross(u.normalized()) * reach;
    std::vector<Vec3> polygon{foot - u - w, foot + u - w, foot + u + w, foot - u + w};
    for (const Plane& keep : cell) polygon = clip(polygon, keep);
    polygons[v.node] = polygon;
    stack.push_back({n.back, cell.size() + 1, {-n.normal, -n.offset}});
    stack.push_back({n.front, cell.size() + 1, {n.normal, n.offset}});
  }
  return polygons;
}

}  // namespace polylab
