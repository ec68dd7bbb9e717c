#include "core/delaunay/delaunay_2d.h"

#include <algorithm>
#include <numeric>

#include "core/delaunay/insertion_order.h"
#include "core/delaunay/triangulation_2d.h"
#include "core/geometry/predicates.h"
#include "core/geometry/random.h"

namespace polylab {

namespace {

// Index along a Hilbert curve over a 2^16 x 2^16 grid.
uint64_t hilbert_index(uint32_t x, uint32_t y) {
  const uint32_t n = 1u << 16;
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    const uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) x = n - 1 - x, y = n - 1 - y;
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace

std::vector<uint32_t> delaunay_2d_order(const std::vector<Vec2>& p) {
  Vec2 lo = p[0], hi = p[0];
  for (const Vec2& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec2 size = (hi - lo).cwiseMax(Vec2(1e-300, 1e-300));
  std::vector<uint64_t> keys(p.size());
  for (uint32_t i = 0; i < p.size(); ++i) {
    const Vec2 t = (p[i] - lo).cwiseQuotient(size) * 65535.0;
    keys[i] = hilbert_index(uint32_t(t.x()), uint32_t(t.y()));
  }
  return biased_randomized_order(keys, 12345);
}

Triangulation2d constrained_delaunay(const std::vector<Vec2>& points,
                                     const Delaunay2dParams& params, Progress& progress,
                                     size_t& duplicates) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not a number");
  if (points.size() < 3)
    throw InputError("a triangulation needs at least 3 points; there are " +
                     std::to_string(points.size()));
  const std::vector<uint32_t> order = delaunay_2d_order(points);
  // A first triangle: the first two distinct points and the first point off their line.
  size_t second = 1;
  while (second < order.size() && points[order[second]] == points[order[0]]) ++second;
  if (second == order.size()) throw InputError("all the points are at one place");
  size_t third = second + 1;
  while (third < order.size() &&
         orient2d(points[order[0]], points[order[second]], points[order[third]]) == 0)
    ++third;
  if (third == order.size())
    throw InputError("all the points lie on one line: there is no triangle to make");
  // The points in their order of insertion, so that points near in the plane are near in
  // memory too while they go in; numbered back to the caller's indices after.
  std::vector<Vec2> sorted(points.size());
  for (size_t k = 0; k < order.size(); ++k) sorted[k] = points[order[k]];
  Triangulation2d tri(std::move(sorted));
  tri.reserve(points.size());
  tri.start(0, uint32_t(second), uint32_t(third));
  // Points at the place of one inserted before, and that one.
  std::vector<std::pair<uint32_t, uint32_t>> repeated;
  for (size_t k = 1; k < second; ++k) repeated.emplace_back(order[k], order[0]);
  for (uint32_t k = uint32_t(second) + 1; k < order.size(); ++k) {
    if (k == third) continue;
    if (k % 4096 == 0) progress.step(double(k) / double(order.size()), "inserting points");
    const uint32_t at = tri.insert(k);
    if (at != k) repeated.emplace_back(order[k], order[at]);
  }
  tri.renumber(order, points);
  duplicates = repeated.size();
  if (params.constraints.empty()) {
    tri.mark_inside(params.inside_only);
    return tri;
  }
  std::vector<uint32_t> same(points.size());  // the inserted point at each point's place
  std::iota(same.begin(), same.end(), 0u);
  for (const auto& [point, at] : repeated) same[point] = at;
  tri.track_vertices();
  for (const auto& [a, b] : params.constraints) {
    if (a >= points.size() || b >= points.size())
      throw InputError("a constraint names point " + std::to_string(std::max(a, b)) +
                       "; there are " + std::to_string(points.size()));
    if (same[a] != same[b]) tri.insert_constraint(same[a], same[b]);
  }
  tri.mark_inside(params.inside_only);
  return tri;
}

Delaunay2d delaunay_2d(const std::vector<Vec2>& points, const Delaunay2dParams& params,
                       Progress& progress) {
  Delaunay2d out;
  out.triangles = constrained_delaunay(points, params, progress, out.duplicates).inside_triangles();
  return out;
}

}  // namespace polylab
