#include "core/hull/convex_hull_2d.h"

#include <algorithm>
#include <numeric>

#include "core/geometry/predicates.h"

namespace polylab {

std::vector<uint32_t> convex_hull_2d(const std::vector<Vec2>& points) {
  std::vector<uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  // Lexicographic order, ties by index so the result does not depend on the sort.
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Vec2 &p = points[a], &q = points[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return a < b;
  });
  order.erase(std::unique(order.begin(), order.end(),
                          [&](uint32_t a, uint32_t b) { return points[a] == points[b]; }),
              order.end());
  if (order.size() < 3) return order;
  // The lower chain left to right, then the upper one right to left, keeping left turns only.
  std::vector<uint32_t> hull;
  auto push = [&](uint32_t i, size_t floor) {
    while (hull.size() > floor &&
           orient2d(points[hull[hull.size() - 2]], points[hull.back()], points[i]) <= 0)
      hull.pop_back();
    hull.push_back(i);
  };
  for (uint32_t i : order) push(i, 1);
  const size_t lower = hull.size();
  for (size_t k = order.size() - 1; k-- > 0;) push(order[k], lower);
  hull.pop_back();  // the first point again
  if (hull.size() == 2 && hull[0] == hull[1]) hull.pop_back();
  return hull;
}

}  // namespace polylab
