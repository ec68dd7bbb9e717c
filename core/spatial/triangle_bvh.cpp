#include "core/spatial/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/ray_triangle.h"

namespace polylab {

namespace {
constexpr uint32_t kLeafSize = 4;

// Written out per axis: the search calls it for every box it meets.
inline double box_distance2(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max(std::max(lo[k] - p[k], p[k] - hi[k]), 0.0);
    d2 += d * d;
  }
  return d2;
}
}  // namespace

TriangleBvh::TriangleBvh(const HalfedgeMesh& mesh) {
  triangles_.reserve(mesh.n_faces());  // exact for triangles; polygons grow it
  face_of_.reserve(mesh.n_faces());
  for (FaceId f : mesh.faces()) {
    const HalfedgeId h0 = mesh.halfedge(f);
    const Vec3& a = mesh.position(mesh.from_vertex(h0));
    for (HalfedgeId h = mesh.next(h0); mesh.next(h) != h0; h = mesh.next(h)) {
      triangles_.push_back(
          {a, mesh.position(mesh.from_vertex(h)), mesh.position(mesh.to_vertex(h))});
      face_of_.push_back(f.idx());
    }
  }
  build_nodes();
}

TriangleBvh::TriangleBvh(const std::vector<std::array<Vec3, 3>>& triangles) {
  triangles_.reserve(triangles.size());
  for (const auto& t : triangles) {
    face_of_.push_back(uint32_t(triangles_.size()));
    triangles_.push_back({t[0], t[1], t[2]});
  }
  build_nodes();
}

// A triangle while the tree is built: the nodes split these, not the triangles themselves, and
// the triangles are put in the leaves' order once at the end.
struct TriangleBvh::BuildItem {
  Vec3 sum;           // a + b + c: three times the centroid, the split key
  uint32_t triangle;  // its index before the build
  uint32_t position;  // its place when its node is split: ties go to the earlier
};

void TriangleBvh::build_nodes() {
  if (triangles_.empty()) return;
  const uint32_t n = uint32_t(triangles_.size());
  std::vector<BuildItem> items(n);
  for (uint32_t i = 0; i < n; ++i) {
    const Triangle& t = triangles_[i];
    items[i] = {t.a + t.b + t.c, i, 0};
  }
  nodes_.reserve(2 * n / kLeafSize + 2);
  nodes_.push_back({});
  build(items, 0, 0, n, 0);
  std::vector<Triangle> triangles(n);
  std::vector<uint32_t> faces(n);
  for (uint32_t i = 0; i < n; ++i) {
    triangles[i] = triangles_[items[i].triangle];
    faces[i] = face_of_[items[i].triangle];
  }
  triangles_.swap(triangles);
  face_of_.swap(faces);
}

void TriangleBvh::build(std::vector<BuildItem>& items, uint32_t node, uint32_t first,
                        uint32_t count, int depth) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  if (count <= kLeafSize || depth > 60) {
    for (uint32_t i = first; i < first + count; ++i) {
      const Triangle& t = triangles_[items[i].triangle];
      lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
      hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
    }
    nodes_[node] = {lo, hi, first, count};
    return;
  }
  // Median split on the longest axis of the centroids: balanced, so queries are O(log n).
  Eigen::Vector3d clo = lo, chi = hi;
  for (uint32_t i = first; i < first + count; ++i) {
    const Vec3 c = items[i].sum / 3;
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
    items[i].position = i;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const uint32_t mid = first + count / 2;
  std::nth_element(items.begin() + first, items.begin() + mid, items.begin() + first + count,
                   [axis](const BuildItem& x, const BuildItem& y) {
                     const double cx = x.sum[axis], cy = y.sum[axis];
                     // Ties by place: the same tree in every library.
                     return cx != cy ? cx < cy : x.position < y.position;
                   });
  const uint32_t left = uint32_t(nodes_.size());
  nodes_.push_back({});
  nodes_.push_back({});
  build(items, left, first, mid - first, depth + 1);
  build(items, left + 1, mid, first + count - mid, depth + 1);
  // A node's box is its children's together (the same as over its triangles, read once).
  nodes_[node] = {nodes_[left].min.cwiseMin(nodes_[left + 1].min),
                  nodes_[left].max.cwiseMax(nodes_[left + 1].max), left, 0};
}

std::vector<TriangleBvh::NodeBox> TriangleBvh::node_boxes() const {
  std::vector<NodeBox> out;
  if (nodes_.empty() || triangles_.empty()) return out;
  std::vector<std::pair<uint32_t, uint32_t>> level{{0, 0}}, next;  // (node, depth)
  while (!level.empty()) {  // breadth first: shallowest first
    next.clear();
    for (const auto& [node, depth] : level) {
      const Node& n = nodes_[node];
      out.push_back({n.min, n.max, node, depth, n.count > 0});
      if (n.count == 0)
        for (uint32_t c = 0; c < 2; ++c) next.emplace_back(n.left_or_first + c, depth + 1);
    }
    std::swap(level, next);
  }
  return out;
}

TriangleBvh::Hit TriangleBvh::closest(const Vec3& p, std::vector<uint32_t>* visited) const {
  return closest_within(p, std::numeric_limits<double>::infinity(), visited);
}

// Visits the triangles in leaves nearer to p than sqrt(bound2), nearer children first;
// `visit(i)` may lower bound2 (a closest-point search) or return true to stop (a test).
template <class Visit>
void TriangleBvh::visit_near(const Vec3& p, const double& bound2, Visit&& visit,
                             std::vector<uint32_t>* visited) const {
  // Each node is on the stack with its box's distance, measured once when its parent opened.
  struct Pending {
    uint32_t node;
    double distance2;
  };
  Pending stack[128];
  int top = 0;
  if (!triangles_.empty()) stack[top++] = {0, box_distance2(p, nodes_[0].min, nodes_[0].max)};
  while (top > 0) {
    const Pending next = stack[--top];
    if (next.distance2 >= bound2) continue;  // the bound may have shrunk since it was pushed
    const Node& n = nodes_[next.node];
    if (visited) visited->push_back(next.node);
    if (n.count > 0) {
      for (uint32_t i = n.left_or_first; i < n.left_or_first + n.count; ++i)
        if (visit(i)) return;
    } else {
      // The nearer child last on the stack, so it is visited first and the bound tightens early.
      const uint32_t l = n.left_or_first, r = l + 1;
      const Pending left{l, box_distance2(p, nodes_[l].min, nodes_[l].max)},
          right{r, box_distance2(p, nodes_[r].min, nodes_[r].max)};
      const bool left_nearer = left.distance2 < right.distance2;
      stack[top++] = left_nearer ? right : left;
      stack[top++] = left_nearer ? left : right;
    }
  }
}

double TriangleBvh::distance2(uint32_t triangle, const Vec3& p, Vec3* closest,
                              TriangleFeature* feature) const {
  const Triangle& t = triangles_[triangle];
  const Vec3 q = closest_point_on_triangle(p, t.a, t.b, t.c, feature);
  if (closest) *closest = q;
  return (q - p).squaredNorm();
}

TriangleBvh::Hit TriangleBvh::closest_within(const Vec3& p, double max_distance,
                                             std::vector<uint32_t>* visited) const {
  if (triangles_.empty()) throw InputError("there is no surface to find a closest point on");
  Hit best;
  best.distance = std::numeric_limits<double>::infinity();
  double best2 = max_distance * max_distance;
  visit_near(
      p, best2,
      [&](uint32_t i) {
        Vec3 q;
        TriangleFeature feature;
        const double d2 = distance2(i, p, &q, &feature);
        if (d2 < best2) best2 = d2, best.point = q, best.triangle = i, best.feature = feature;
        return false;
      },
      visited);
  if (best.triangle != UINT32_MAX) best.distance = std::sqrt(best2);
  return best;
}

bool TriangleBvh::any_within(const Vec3& p, double distance, uint32_t& hint) const {
  const double bound2 = distance * distance;
  if (hint < triangles_.size() && distance2(hint, p) < bound2) return true;
  bool found = false;
  visit_near(p, bound2, [&](uint32_t i) {
    if (distance2(i, p) < bound2) hint = i, found = true;
    return found;
  });
  return found;
}

namespace {

// Entry distance of the ray into a box (slab test), or infinity when it misses within max_t.
double ray_box_entry(const Vec3& origin, const Vec3& inverse, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi, double max_t) {
  double t0 = 0, t1 = max_t;
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - origin[k]) * inverse[k], b = (hi[k] - origin[k]) * inverse[k];
    if (a > b) std::swap(a, b);
    // NaN (a zero direction component on the slab's plane) must not shrink the interval.
    if (a > t0) t0 = a;
    if (b < t1) t1 = b;
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace

TriangleBvh::Hit TriangleBvh::raycast(const Vec3& origin, const Vec3& direction,
                                      double max_t) const {
  Hit best;
  best.distance = std::numeric_limits<double>::infinity();
  if (triangles_.empty()) return best;
  const Vec3 inverse = direction.cwiseInverse();
  double best_t = max_t;
  struct Entry {
    uint32_t node;
    double t;
  };
  Entry stack[128];
  int top = 0;
  const double t_root = ray_box_entry(origin, inverse, nodes_[0].min, nodes_[0].max, best_t);
  if (std::isfinite(t_root)) stack[top++] = {0, t_root};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t >= best_t) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (uint32_t i = n.left_or_first; i < n.left_or_first + n.count; ++i) {
        const Triangle& tri = triangles_[i];
        const double t = ray_triangle(origin, direction, tri.a, tri.b, tri.c);
        if (t < best_t) best_t = t, best.triangle = i;
      }
      continue;
    }
    const uint32_t l = n.left_or_first, r = l + 1;
    const double tl = ray_box_entry(origin, inverse, nodes_[l].min, nodes_[l].max, best_t);
    const double tr = ray_box_entry(origin, inverse, nodes_[r].min, nodes_[r].max, best_t);
    // The nearer child last, so it is searched first and the far one is often skipped.
    const bool left_first = tl <= tr;
    const Entry near_child{left_first ? l : r, left_first ? tl : tr};
    const Entry far_child{left_first ? r : l, left_first ? tr : tl};
    if (std::isfinite(far_child.t) && top < 127) stack[top++] = far_child;
    if (std::isfinite(near_child.t) && top < 127) stack[top++] = near_child;
  }
  if (best.triangle != UINT32_MAX) {
    best.distance = best_t;
    best.point = origin + best_t * direction;
  }
  return best;
}

Vec3 TriangleBvh::triangle_normal(uint32_t triangle) const {
  const Triangle& t = triangles_[triangle];
  const Vec3 n = (t.b - t.a).cross(t.c - t.a);
  const double length = n.norm();
  return length > 0 ? Vec3(n / length) : Vec3::Zero();
}

Vec3 TriangleBvh::barycentric(uint32_t triangle, const Vec3& p) const {
  const Triangle& t = triangles_[triangle];
  const Vec3 v0 = t.b - t.a, v1 = t.c - t.a, v2 = p - t.a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0),
               d21 = v2.dot(v1);
  const double denom = d00 * d11 - d01 * d01;
  if (!(std::abs(denom) > 0)) return Vec3(1, 0, 0);
  const double v = (d11 * d20 - d01 * d21) / denom, w = (d00 * d21 - d01 * d20) / denom;
  return Vec3(1 - v - w, v, w);
}

}  // namespace polylab
