#include "core/reconstruction/point_distance.h"

#include <cmath>

#include "core/spatial/point_kdtree.h"

namespace polylab {

std::vector<char> nodes_near_points(const std::vector<Vec3>& points, const ScalarGrid& grid,
                                    double band) {
  std::vector<char> near(grid.size(), 0);
  const int reach = int(std::ceil(band / grid.cell));
  const double band2 = band * band;
  for (const Vec3& p : points) {
    const Vec3 c = (p - grid.origin) / grid.cell;
    const int ci = int(std::lround(c.x())), cj = int(std::lround(c.y())), ck = int(std::lround(c.z()));
    for (int k = std::max(0, ck - reach); k <= std::min(grid.nz - 1, ck + reach); ++k)
      for (int j = std::max(0, cj - reach); j <= std::min(grid.ny - 1, cj + reach); ++j)
        for (int i = std::max(0, ci - reach); i <= std::min(grid.nx - 1, ci + reach); ++i)
          if ((grid.node(i, j, k) - p).squaredNorm() <= band2) near[grid.index(i, j, k)] = 1;
  }
  return near;
}

void signed_distance_from_points(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 ScalarGrid& grid, const PointDistanceParams& params,
                                 Progress& progress) {
  if (points.empty() || normals.size() != points.size())
    throw InputError("a signed distance needs points with one normal each");
  if (!(params.band > 0)) throw InputError("the distance band must be positive");
  const PointKdTree tree(points);
  const std::vector<char> near = nodes_near_points(points, grid, params.band);
  const size_t k = size_t(std::max(1, params.k));
  const double sigma = params.sigma > 0 ? params.sigma : 0.5 * params.band;
  const double inv = 1 / (sigma * sigma);
  std::vector<uint32_t> index(k);
  std::vector<double> d2(k);
  for (int kz = 0; kz < grid.nz; ++kz) {
    progress.step(double(kz) / grid.nz, "signed distance");
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const size_t n = grid.index(i, j, kz);
        if (!near[n]) {
          grid.values[n] = NAN;
          continue;
        }
        const Vec3 x = grid.node(i, j, kz);
        const size_t m = tree.knn(x, k, index.data(), d2.data());
        double sum = 0, weight = 0;
        for (size_t q = 0; q < m; ++q) {
          const double w = std::exp(-(d2[q] - d2[0]) * inv);  // relative to the nearest: no underflow
          sum += w * (x - points[index[q]]).dot(normals[index[q]]);
          weight += w;
        }
        grid.values[n] = float(sum / weight);
      }
  }
}

size_t classify_unknown_nodes(ScalarGrid& grid, float value) {
  std::vector<char> reached(grid.size(), 0);
  std::vector<size_t> stack;
  auto push = [&](int i, int j, int k) {
    const size_t n = grid.index(i, j, k);
    if (!reached[n] && std::isnan(grid.values[n])) {
      reached[n] = 1;
      stack.push_back(n);
    }
  };
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i == grid.nx - 1 || j == grid.ny - 1 || k == grid.nz - 1)
          push(i, j, k);
  const size_t sy = size_t(grid.nx), sz = size_t(grid.nx) * size_t(grid.ny);
  while (!stack.empty()) {
    const size_t n = stack.back();
    stack.pop_back();
    const int i = int(n % sy), j = int((n / sy) % size_t(grid.ny)), k = int(n / sz);
    if (i > 0) push(i - 1, j, k);
    if (i + 1 < grid.nx) push(i + 1, j, k);
    if (j > 0) push(i, j - 1, k);
    if (j + 1 < grid.ny) push(i, j + 1, k);
    if (k > 0) push(i, j, k - 1);
    if (k + 1 < grid.nz) push(i, j, k + 1);
  }
  size_t enclosed = 0;
  for (size_t n = 0; n < grid.size(); ++n) {
    if (!std::isnan(grid.values[n])) continue;
    grid.values[n] = reached[n] ? value : -value;
    enclosed += !reached[n];
  }
  return enclosed;
}

}  // namespace polylab
