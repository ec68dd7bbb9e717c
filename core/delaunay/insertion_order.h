// The biased randomized insertion order of the incremental Delaunay algorithms (Amenta, Choi
// and Rote 2003): rounds of doubling size drawn at random, each round sorted along a space-
// filling curve, so that each point lands near the last while the expected work stays
// O(n log n). The caller gives each point's position on its curve (Hilbert in 2D, Morton in 3D).
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "core/geometry/random.h"

namespace polylab {

/// The points' order of insertion; ties on the curve go by index.
inline std::vector<uint32_t> biased_randomized_order(const std::vector<uint64_t>& curve_keys,
                                                     uint64_t seed) {
  std::vector<uint32_t> order(curve_keys.size());
  std::iota(order.begin(), order.end(), 0u);
  Random random(seed);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[random.below(i)]);
  // Each round sorted as (key, index) pairs, which sort in cache where the keys looked up
  // through the indices would not.
  std::vector<std::pair<uint64_t, uint32_t>> round;
  size_t begin = 0, end = std::min<size_t>(order.size(), 64);
  while (begin < order.size()) {
    round.clear();
    for (size_t k = begin; k < end; ++k) round.emplace_back(curve_keys[order[k]], order[k]);
    std::sort(round.begin(), round.end());
    for (size_t k = begin; k < end; ++k) order[k] = round[k - begin].second;
    begin = end;
    end = std::min(order.size(), 2 * end);
  }
  return order;
}

}  // namespace polylab
