#include "core/pointcloud/subsample.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "core/geometry/random.h"
#include "core/pointcloud/point_cloud.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

std::vector<char> random_subset(size_t n, size_t count, uint64_t seed) {
  // A partial Fisher-Yates shuffle picks `count` distinct indices.
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  Random rng(seed);
  for (size_t i = 0; i < count; ++i) std::swap(order[i], order[i + size_t(rng.below(n - i))]);
  std::vector<char> keep(n, 0);
  for (size_t i = 0; i < count; ++i) keep[order[i]] = 1;
  return keep;
}

// Yuksel (2015), section 3: weights (1 - d / 2r)^8 between points closer than 2r, r the
// radius of `count` disks packed on the area; eliminate the heaviest point until `count` stay.
std::vector<char> eliminate(const PointKdTree& tree, size_t count, double area,
                            Progress& progress) {
  const std::vector<Vec3>& points = tree.points();
  const size_t n = points.size();
  const double r_max = std::sqrt(area / (2 * std::sqrt(3.0) * double(count)));
  const double reach = 2 * r_max;
  std::vector<std::vector<std::pair<uint32_t, float>>> neighbours(n);
  std::vector<double> weight(n, 0);
  std::vector<uint32_t> found;
  std::vector<double> d2;
  for (size_t step = 0; step < n; ++step) {
    const size_t i = tree.leaf_order()[step];  // neighbours after each other
    if ((step & 0xFFF) == 0) progress.step(0.5 * double(step) / double(n), "neighbourhoods");
    found.clear();
    d2.clear();
    tree.radius(points[i], reach, found, &d2);
    for (size_t j = 0; j < found.size(); ++j) {
      if (found[j] == i) continue;
      const float w = float(std::pow(1 - std::sqrt(d2[j]) / reach, 8));
      neighbours[i].push_back({found[j], w});
      weight[i] += w;
    }
  }
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item> heap;
  for (uint32_t i = 0; i < n; ++i) heap.push({weight[i], i});
  std::vector<char> keep(n, 1);
  size_t left = n;
  while (left > count && !heap.empty()) {
    const auto [w, i] = heap.top();
    heap.pop();
    if (!keep[i] || w != weight[i]) continue;  // stale entry
    keep[i] = 0;
    --left;
    if ((left & 0xFFF) == 0)
      progress.step(0.5 + 0.5 * double(n - left) / double(n - count), "eliminating");
    for (const auto& [j, wij] : neighbours[i]) {
      if (!keep[j]) continue;
      weight[j] -= wij;
      heap.push({weight[j], j});
    }
  }
  return keep;
}

}  // namespace

std::vector<char> subsample(const HalfedgeMesh& cloud, const SubsampleParams& params,
                            Progress& progress) {
  const std::vector<Vec3> points = checked_points(cloud, 1, "subsampling");
  const size_t n = points.size(), count = std::min(params.count, n);
  std::vector<char> dense;
  if (count == n) {
    dense.assign(n, 1);
  } else if (params.method == SubsampleMethod::Random) {
    dense = random_subset(n, count, params.seed);
  } else {
    const PointKdTree tree(points);
    double area = params.surface_area;
    if (!(area > 0)) {  // a triangular lattice of the points' spacing covers this much
      const double s = mean_point_spacing(tree);
      area = 0.5 * std::sqrt(3.0) * s * s * double(n);
    }
    dense = eliminate(tree, count, area, progress);
  }
  return by_vertex<char>(cloud, dense, 0);
}

}  // namespace polylab
