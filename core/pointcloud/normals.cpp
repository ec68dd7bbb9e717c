#include "core/pointcloud/normals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <queue>

#include "core/parallel/parallel_for.h"
#include "core/pointcloud/point_cloud.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

// The smallest-variance direction of the points; false when they have no spread across two
// directions (a degenerate neighbourhood).
bool pca_normal(const std::vector<Vec3>& points, const uint32_t* index, size_t m, Vec3& normal) {
  Vec3 mean = Vec3::Zero();
  for (size_t j = 0; j < m; ++j) mean += points[index[j]];
  mean /= double(m);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (size_t j = 0; j < m; ++j) {
    const Vec3 d = points[index[j]] - mean;
    c += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(c);
  const Vec3 values = eigen.eigenvalues();  // ascending
  // computeDirect's closed form is accurate to about 1e-9 of the largest value.
  if (!(values[1] > 1e-6 * values[2]) || !(values[2] > 0)) return false;
  normal = eigen.eigenvectors().col(0).normalized();
  return true;
}

}  // namespace

std::vector<Vec3> estimate_normals(const HalfedgeMesh& cloud, const NormalParams& params,
                                   Progress& progress, NormalReport* report) {
  const std::vector<Vec3> points = checked_points(cloud, 3, "normal estimation");
  const size_t n = points.size();
  const size_t k = std::min(size_t(std::max(3, params.k)), n - 1);
  const PointKdTree tree(points);
  std::vector<Vec3> normal(n);
  // The neighbour graph: k nearest of each point (also used for orientation).
  std::vector<uint32_t> graph;
  {
    const double begin = progress.range_begin(), end = progress.range_end();
    progress.set_range(begin, begin + 0.3 * (end - begin));
    graph = self_knn(tree, k, &progress);
    // Planes fitted in the tree's leaf order (neighbours after each other), chunks of it in
    // parallel: each point's normal and flag are its own.
    progress.set_range(begin + 0.3 * (end - begin), begin + 0.5 * (end - begin));
    std::vector<uint8_t> fitted(n, 0);
    parallel_for(
        n, 2048,
        [&](size_t first, size_t last) {
          std::vector<uint32_t> index(k + 1), within;
          for (size_t step = first; step < last; ++step) {
            const size_t i = tree.leaf_order()[step];
            bool ok;
            if (params.radius > 0) {
              tree.radius(points[i], params.radius, within);
              ok =
                  within.size() >= 3 && pca_normal(points, within.data(), within.size(), normal[i]);
            } else {  // the point and its k neighbours
              index[0] = uint32_t(i);
              std::copy(graph.begin() + long(i * k), graph.begin() + long((i + 1) * k),
                        index.begin() + 1);
              ok = pca_normal(points, index.data(), k + 1, normal[i]);
            }
            fitted[i] = ok;
          }
        },
        &progress, "fitting planes");
    progress.set_range(begin, end);
    size_t degenerate = 0, first_degenerate = 0;
    for (size_t step = 0; step < n; ++step) {
      const size_t i = tree.leaf_order()[step];
      if (!fitted[i] && degenerate++ == 0) first_degenerate = i;
    }
    if (degenerate > 0)
      throw InputError(std::to_string(degenerate) + " points (the first is point " +
                       std::to_string(first_degenerate) +
                       ") have neighbourhoods with no spread (duplicate or collinear points); "
                       "raise k or the radius, or run points.downsample first");
  }
  NormalReport r;
  if (params.orient == NormalOrientation::Viewpoint) {
    for (size_t i = 0; i < n; ++i)
      if (normal[i].dot(params.viewpoint - points[i]) < 0) normal[i] = -normal[i];
  } else if (params.orient == NormalOrientation::Mst) {
    // Prim's algorithm over the symmetrized k-nearest graph, from the highest point of each
    // connected part; each normal is flipped to agree with its tree parent's.
    // The symmetric neighbour graph in compressed rows (one allocation, not one per point),
    // each row in the order the pairs are met.
    std::vector<uint32_t> offset(n + 1, 0);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < k; ++j) {
        ++offset[i + 1];
        ++offset[graph[i * k + j] + 1];
      }
    for (size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
    std::vector<uint32_t> neighbor(offset[n]), fill(offset.begin(), offset.end() - 1);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < k; ++j) {
        const uint32_t o = graph[i * k + j];
        neighbor[fill[i]++] = o;
        neighbor[fill[o]++] = uint32_t(i);
      }
    std::vector<char> done(n, 0);
    std::vector<uint32_t> by_height(n);
    for (uint32_t i = 0; i < n; ++i) by_height[i] = i;
    std::sort(by_height.begin(), by_height.end(),
              [&](uint32_t a, uint32_t b) { return points[a].z() > points[b].z(); });
    using Item = std::pair<double, std::pair<uint32_t, uint32_t>>;  // weight, (point, parent)
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    size_t oriented = 0;
    for (uint32_t root : by_height) {
      if (done[root]) continue;
      ++r.trees;
      if (normal[root].z() < 0) normal[root] = -normal[root];
      heap.push({0.0, {root, root}});
      while (!heap.empty()) {
        const auto [w, edge] = heap.top();
        heap.pop();
        const uint32_t i = edge.first, parent = edge.second;
        if (done[i]) continue;
        done[i] = 1;
        if (normal[i].dot(normal[parent]) < 0) normal[i] = -normal[i];
        if ((++oriented & 0xFFF) == 0)
          progress.step(0.5 + 0.5 * double(oriented) / double(n), "orienting");
        for (uint32_t at = offset[i]; at < offset[i + 1]; ++at) {
          const uint32_t j = neighbor[at];
          if (done[j]) continue;
          // Parallel normals make a cheap edge, unless the neighbour lies along them: across
          // a thin sheet (an ear, a wall) the normals are parallel too, and opposite.
          const Vec3 d = (points[j] - points[i]).normalized();
          const double across = std::max(std::abs(normal[i].dot(d)), std::abs(normal[j].dot(d)));
          heap.push({1 - std::abs(normal[i].dot(normal[j])) + across, {j, i}});
        }
      }
    }
  }
  if (report) *report = r;
  return by_vertex<Vec3>(cloud, normal, Vec3::UnitZ());
}

}  // namespace polylab
