#include "core/pointcloud/outliers.h"

#include <cmath>

#include "core/pointcloud/point_cloud.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

std::vector<char> find_inliers(const HalfedgeMesh& cloud, const OutlierParams& params,
                               Progress& progress) {
  const std::vector<Vec3> points = checked_points(cloud, 2, "outlier removal");
  const PointKdTree tree(points);
  const size_t n = points.size();
  std::vector<char> keep_dense(n, 1);
  if (params.method == OutlierMethod::Statistical) {
    const size_t k = size_t(std::max(1, params.k));
    std::vector<double> mean_distance(n);
    std::vector<uint32_t> index(k + 1);
    std::vector<double> d(k + 1);
    for (size_t step = 0; step < n; ++step) {
      const size_t i = tree.leaf_order()[step];  // neighbours after each other
      if ((step & 0xFFF) == 0) progress.step(0.9 * double(step) / double(n), "neighbour distances");
      const size_t m = tree.knn(points[i], k + 1, index.data(), d.data());
      double sum = 0;
      for (size_t j = 1; j < m; ++j) sum += std::sqrt(d[j]);  // j = 0 is the point itself
      mean_distance[i] = m > 1 ? sum / double(m - 1) : 0;
    }
    double mean = 0, square = 0;
    for (double x : mean_distance) mean += x;
    mean /= double(n);
    for (double x : mean_distance) square += (x - mean) * (x - mean);
    const double threshold = mean + params.std_ratio * std::sqrt(square / double(n));
    for (size_t i = 0; i < n; ++i) keep_dense[i] = mean_distance[i] <= threshold;
  } else {
    if (!(params.radius > 0)) throw InputError("radius outlier removal needs a positive radius");
    std::vector<uint32_t> found;
    for (size_t step = 0; step < n; ++step) {
      const size_t i = tree.leaf_order()[step];  // neighbours after each other
      if ((step & 0xFFF) == 0) progress.step(0.9 * double(step) / double(n), "counting neighbours");
      tree.radius(points[i], params.radius, found);
      keep_dense[i] = long(found.size()) - 1 >= params.min_neighbors;  // without itself
    }
  }
  return by_vertex<char>(cloud, keep_dense, 0);
}

}  // namespace polylab
