// Morton (Z-order) keys of 3D points (Morton 1966): each coordinate quantised to 21 bits over
// the points' bounding box and the bits interleaved, so that points close on the curve are
// close in space. Sorting by the key gives an order that walks space coherently: insertion
// orders (Delaunay) and query orders (ICP) that touch memory in cache.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// 21 bits spread to every third bit of 63.
inline uint64_t spread_bits_3d(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/// Every point's key over the points' bounding box (not empty points).
inline std::vector<uint64_t> morton_keys(const std::vector<Vec3>& p) {
  Vec3 lo = p[0], hi = p[0];
  for (const Vec3& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec3 size = (hi - lo).cwiseMax(Vec3::Constant(1e-300));
  std::vector<uint64_t> keys(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3 t = (p[i] - lo).cwiseQuotient(size) * 2097151.0;
    keys[i] = spread_bits_3d(uint64_t(t.x())) | spread_bits_3d(uint64_t(t.y())) << 1 |
              spread_bits_3d(uint64_t(t.z())) << 2;
  }
  return keys;
}

/// The point indices along the curve; ties by index. O(n log n).
inline std::vector<uint32_t> morton_order(const std::vector<Vec3>& p) {
  if (p.empty()) return {};
  const std::vector<uint64_t> keys = morton_keys(p);
  std::vector<std::pair<uint64_t, uint32_t>> keyed(p.size());
  for (size_t i = 0; i < p.size(); ++i) keyed[i] = {keys[i], uint32_t(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint32_t> order(p.size());
  for (size_t i = 0; i < p.size(); ++i) order[i] = keyed[i].second;
  return order;
}

}  // namespace polylab
