#include "core/reconstruction/point_distance.h"

#include <algorithm>
#include <cmath>

#include "core/mesh/measures.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/poisson_reconstruction.h"
#include "core/spatial/mesh_signed_distance.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

double distance_band(double spacing, double cell) {
  return std::max(3 * cell, std::min(4 * spacing, 6 * cell));
}

std::vector<char> nodes_near_points(const std::vector<Vec3>& points, const ScalarGrid& grid,
                                    double band) {
  std::vector<char> near(grid.size(), 0);
  // Dense points share their nearest nodes: each such node marks the nodes within the band
  // plus half a cell diagonal of it, which covers every point that has it as nearest.
  std::vector<uint64_t> keys;
  keys.reserve(points.size());
  for (const Vec3& p : points) {
    const Vec3 c = (p - grid.origin) / grid.cell;
    const int64_t i = std::clamp<int64_t>(std::lround(c.x()), 0, grid.nx - 1),
                  j = std::clamp<int64_t>(std::lround(c.y()), 0, grid.ny - 1),
                  k = std::clamp<int64_t>(std::lround(c.z()), 0, grid.nz - 1);
    keys.push_back(uint64_t(grid.index(int(i), int(j), int(k))));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  const double reach_length = band + 0.5 * std::sqrt(3.0) * grid.cell;
  const int reach = int(std::ceil(reach_length / grid.cell));
  const double reach2 = (reach_length / grid.cell) * (reach_length / grid.cell);
  const size_t sy = size_t(grid.nx), sz = sy * size_t(grid.ny);
  for (uint64_t key : keys) {
    const int ci = int(key % sy), cj = int((key / sy) % size_t(grid.ny)), ck = int(key / sz);
    for (int k = std::max(0, ck - reach); k <= std::min(grid.nz - 1, ck + reach); ++k)
      for (int j = std::max(0, cj - reach); j <= std::min(grid.ny - 1, cj + reach); ++j) {
        const double djk = double((j - cj) * (j - cj) + (k - ck) * (k - ck));
        if (djk > reach2) continue;
        for (int i = std::max(0, ci - reach); i <= std::min(grid.nx - 1, ci + reach); ++i)
          if (djk + double((i - ci) * (i - ci)) <= reach2) near[grid.index(i, j, k)] = 1;
      }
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
          const double w =
              std::exp(-(d2[q] - d2[0]) * inv);  // relative to the nearest: no underflow
          sum += w * (x - points[index[q]]).dot(normals[index[q]]);
          weight += w;
        }
        grid.values[n] = float(sum / weight);
      }
  }
}

Classification classify_unknown_nodes(ScalarGrid& grid, float value) {
  // Connected regions of unknown nodes: the one touching the grid's border is outside; any
  // other takes the sign most of the known nodes around it have (the true inside is ringed by
  // negative nodes; a small pocket inside the band itself, between random samples, by nodes
  // of either sign).
  const size_t sy = size_t(grid.nx), sz = size_t(grid.nx) * size_t(grid.ny);
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> region(grid.size(), kNone);
  auto on_border = [&](size_t n) {
    const int i = int(n % sy), j = int((n / sy) % size_t(grid.ny)), k = int(n / sz);
    return i == 0 || j == 0 || k == 0 || i == grid.nx - 1 || j == grid.ny - 1 || k == grid.nz - 1;
  };
  auto neighbours = [&](size_t n, size_t out[6]) {
    const int i = int(n % sy), j = int((n / sy) % size_t(grid.ny)), k = int(n / sz);
    int m = 0;
    if (i > 0) out[m++] = n - 1;
    if (i + 1 < grid.nx) out[m++] = n + 1;
    if (j > 0) out[m++] = n - sy;
    if (j + 1 < grid.ny) out[m++] = n + sy;
    if (k > 0) out[m++] = n - sz;
    if (k + 1 < grid.nz) out[m++] = n + sz;
    return m;
  };
  std::vector<float> sign;  // per region
  std::vector<size_t> stack, members;
  Classification out;
  // Region 0 is the border's: flood it first so that it is outside whatever its neighbours.
  std::vector<size_t> seeds;
  for (size_t n = 0; n < grid.size(); ++n)
    if (std::isnan(grid.values[n]) && on_border(n)) seeds.push_back(n);
  for (size_t n = 0; n < grid.size(); ++n)
    if (std::isnan(grid.values[n]) && !on_border(n)) seeds.push_back(n);
  for (size_t seed : seeds) {
    if (region[seed] != kNone) continue;
    const uint32_t id = uint32_t(sign.size());
    const bool border = id == 0 && on_border(seed);
    size_t negative = 0, positive = 0;
    members.clear();
    region[seed] = id;
    stack.push_back(seed);
    // The border region also grows from every other border node.
    if (border)
      for (size_t n : seeds) {
        if (!on_border(n)) break;
        if (region[n] == kNone) {
          region[n] = id;
          stack.push_back(n);
        }
      }
    while (!stack.empty()) {
      const size_t n = stack.back();
      stack.pop_back();
      members.push_back(n);
      size_t nb[6];
      const int m = neighbours(n, nb);
      for (int q = 0; q < m; ++q) {
        const float v = grid.values[nb[q]];
        if (std::isnan(v)) {
          if (region[nb[q]] == kNone) {
            region[nb[q]] = id;
            stack.push_back(nb[q]);
          }
        } else if (v < 0) {
          ++negative;
        } else {
          ++positive;
        }
      }
    }
    const bool inside = !border && negative >= positive;
    sign.push_back(inside ? -1.0f : 1.0f);
    if (inside) out.enclosed += members.size();
    if (border) out.leaks = negative;  // inside nodes that touch the outside
  }
  for (size_t n = 0; n < grid.size(); ++n) {
    if (region[n] != kNone)
      grid.values[n] = value * sign[region[n]];
    else
      out.inside_band += grid.values[n] < 0;
  }
  return out;
}

HalfedgeMesh closing_surface(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                             int resolution, Progress& progress) {
  PoissonParams poisson;
  poisson.depth = std::clamp(int(std::lround(std::log2(1.1 * resolution))), 4, 9);
  return reconstruct_poisson(points, normals, poisson, progress);
}

ScalarGrid closing_grid(const std::vector<Vec3>& points, const HalfedgeMesh& closing,
                        int resolution, int margin) {
  const BoundingBox box = BoundingBox::of(points);
  BoundingBox cover = box;
  cover.add(bounding_box(closing));
  // At least the band around the points, so that the method's own values never reach the
  // grid's border (where a surface would end open).
  const double cell = (box.max - box.min).maxCoeff() / resolution;
  const double band = distance_band(mean_point_spacing(points), cell);
  return grid_over(box, resolution, std::max(margin, int(std::ceil(band / cell)) + 1), cover);
}

void close_with_surface(ScalarGrid& grid, const HalfedgeMesh& closing,
                        const std::vector<Vec3>& points, double band, Progress& progress,
                        std::vector<float>* own_share) {
  ProgressStages stage(progress);
  if (own_share) own_share->assign(grid.size(), 0.0f);
  if (closing.n_vertices() == 0) {
    classify_unknown_nodes(grid, float(band));
    return;
  }
  // The closing surface's own signed distance near it (exact, by pseudonormals: thin parts
  // keep their sign), then the rest classified inside and outside (its band is closed, as it
  // is).
  stage(0, 0.7);
  ScalarGrid closed = grid;
  {
    // Points over its faces, no farther apart than half the band (its faces are large where
    // the octree is coarse), mark the nodes near it.
    std::vector<Vec3> samples;
    const double spacing = 0.5 * band;
    for (FaceId f : closing.faces()) {
      const HalfedgeId h = closing.halfedge(f);
      const Vec3 a = closing.position(closing.from_vertex(h)),
                 b = closing.position(closing.to_vertex(h)),
                 c = closing.position(closing.to_vertex(closing.next(h)));
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const int m = std::max(1, int(std::ceil(longest / spacing)));
      for (int i = 0; i <= m; ++i)
        for (int j = 0; i + j <= m; ++j)
          samples.push_back(a + (double(i) / m) * (b - a) + (double(j) / m) * (c - a));
    }
    const std::vector<char> near = nodes_near_points(samples, closed, band);
    const MeshSignedDistance distance(closing);
    for_each_node(closed, progress, "closing the field", [&](int i, int j, int k, size_t n) {
      closed.values[n] = near[n] ? float(distance(closed.node(i, j, k), band)) : NAN;
    });
  }
  classify_unknown_nodes(closed, float(band));
  // The method's own value near the points, blended into the closing surface's over the outer
  // half of the band.
  stage(0.7, 1);
  const PointKdTree data(points);
  for_each_node(grid, progress, "closing the field", [&](int i, int j, int k, size_t n) {
    float& value = grid.values[n];
    if (std::isnan(value)) {
      value = closed.values[n];
      return;
    }
    double to_data;
    data.nearest(grid.node(i, j, k), &to_data);
    const double w = std::clamp(2 * (band - std::sqrt(to_data)) / band, 0.0, 1.0);
    value = float(w * value + (1 - w) * closed.values[n]);
    if (own_share) (*own_share)[n] = float(w);
  });
}

ScalarGrid closed_signed_distance(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                  int resolution, int margin, Progress& progress) {
  ProgressStages stage(progress);
  stage(0, 0.5);
  const HalfedgeMesh closing = closing_surface(points, normals, resolution, progress);
  ScalarGrid grid = closing_grid(points, closing, resolution, margin);
  const double band = distance_band(mean_point_spacing(points), grid.cell);
  stage(0.5, 0.7);
  signed_distance_from_points(points, normals, grid, {6, band, 0}, progress);
  stage(0.7, 1);
  close_with_surface(grid, closing, points, band, progress);
  return grid;
}

}  // namespace polylab
