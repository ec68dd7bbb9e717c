#include "core/reconstruction/poisson_reconstruction.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

#include "core/geometry/bbox.h"
#include "core/isosurface/dual_marching_cubes.h"
#include "core/mesh/build.h"
#include "core/reconstruction/poisson_octree.h"
#include "core/reconstruction/surface_trim.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The value the indicator takes at the surface: 0 outside, -1 inside (V points outward, so
// chi grows outward), so the samples are screened toward -1/2.
constexpr double kSurfaceValue = -0.5;

constexpr int stencil_index(int dx, int dy, int dz) {
  return (dz + 2) * 25 + (dy + 2) * 5 + (dx + 2);
}

// The same-depth operators for unit width as 5x5x5 stencils (offsets in [-2, 2]^3):
// stiffness(d) = int grad B_o . grad B_(o+d), and divergence[axis](d) = int dB_o/dx_axis B_p
// for a field node p = o - d. At width w they scale by w and w^2.
struct Stencils {
  double stiffness[125];
  double divergence[3][125];
  Stencils() {
    const bspline2::Integrals& I = bspline2::integrals();
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const double mx = I.mass[dx + 2], my = I.mass[dy + 2], mz = I.mass[dz + 2];
          const int i = stencil_index(dx, dy, dz);
          stiffness[i] = I.stiffness[dx + 2] * my * mz + mx * I.stiffness[dy + 2] * mz +
                         mx * my * I.stiffness[dz + 2];
          divergence[0][i] = I.mixed[dx + 2] * my * mz;
          divergence[1][i] = mx * I.mixed[dy + 2] * mz;
          divergence[2][i] = mx * my * I.mixed[dz + 2];
        }
  }
};
const Stencils& stencils() {
  static const Stencils s;
  return s;
}

// The 27 splines that are non-zero at a point: their nodes (kNoNode where absent) and values.
struct SplineSupport {
  uint32_t node[27];
  double weight[27];
};

SplineSupport support_at(const OctreeLayer& layer, uint32_t n, const Vec3& unit_position) {
  const double scale = double(1 << layer.depth);
  double w[3][3];
  for (int axis = 0; axis < 3; ++axis) {
    const double t = unit_position[axis] * scale - layer.coordinate(n, axis);
    bspline2::weights(std::clamp(t, 0.0, 1.0), w[axis]);
  }
  SplineSupport s;
  layer.neighbours27(n, s.node);
  int k = 0;
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y) {
      const double wyz = w[1][y] * w[2][z];
      for (int x = 0; x < 3; ++x) s.weight[k++] = w[0][x] * wyz;
    }
  return s;
}

// A cluster of the samples in one node (Kazhdan and Hoppe 2013, section 4.4: coarse depths
// screen the clusters' weighted centres, not every sample).
struct Cluster {
  SplineSupport support;
  double weight;  // alpha 2^depth times the samples' area
};

// sum_d stencil(d) local[z + dz][y + dy][x + dx] over d in [-2, 2]^3.
inline double stencil_at(const double* stencil, const double local[6][6][6], int x, int y, int z) {
  double sum = 0;
  const double* s = stencil;
  for (int dz = -2; dz <= 2; ++dz)
    for (int dy = -2; dy <= 2; ++dy) {
      const double* row = &local[z + dz][y + dy][x - 2];
      sum += s[0] * row[0] + s[1] * row[1] + s[2] * row[2] + s[3] * row[3] + s[4] * row[4];
      s += 5;
    }
  return sum;
}

// out[o] (+)= scale * sum_d stencil(d) field[o + d] for the active nodes o, block by block:
// the eight siblings gather their 6x6x6 neighbourhood once. `field` holds every node of the
// layer, or only the active ones (the others count as 0); `out` has one entry per active node.
void apply_stencil(const OctreeLayer& layer, const double* stencil, double scale,
                   const std::vector<double>& field, std::vector<double>& out, bool add) {
  double local[6][6][6];
  for (uint32_t b = 0; b < layer.active_blocks; ++b) {
    gather_block(layer, b, field, local);
    for (uint32_t c = 0; c < 8; ++c) {
      const double v = scale * stencil_at(stencil, local, 2 + int(c & 1), 2 + int((c >> 1) & 1),
                                          2 + int(c >> 2));
      double& o = out[8 * b + c];
      o = add ? o + v : v;
    }
  }
}

// The system of one depth: (stiffness + screening) x = b over the active nodes (the first
// active_size() of the layer), its vectors holding the active nodes only.
class DepthSystem {
 public:
  DepthSystem(const OctreeLayer& layer, std::vector<Cluster> clusters)
      : layer_(layer), width_(1.0 / double(1 << layer.depth)), clusters_(std::move(clusters)) {
    const size_t n = layer.active_size();
    for (Cluster& cluster : clusters_)  // ghosts carry no unknown
      for (int k = 0; k < 27; ++k)
        if (cluster.support.node[k] >= n) cluster.support.weight[k] = 0;
    diagonal_.assign(n, width_ * stencils().stiffness[stencil_index(0, 0, 0)]);
    for (const Cluster& cluster : clusters_)
      for (int k = 0; k < 27; ++k)
        if (cluster.support.weight[k] != 0)
          diagonal_[cluster.support.node[k]] +=
              cluster.weight * cluster.support.weight[k] * cluster.support.weight[k];
  }

  size_t size() const { return diagonal_.size(); }
  const std::vector<Cluster>& clusters() const { return clusters_; }

  // y = A x on the active nodes.
  void apply(const std::vector<double>& x, std::vector<double>& y) const {
    apply_stencil(layer_, stencils().stiffness, width_, x, y, false);
    for (const Cluster& cluster : clusters_) {
      const SplineSupport& s = cluster.support;
      double value = 0;
      for (int k = 0; k < 27; ++k)
        if (s.weight[k] != 0) value += s.weight[k] * x[s.node[k]];
      value *= cluster.weight;
      for (int k = 0; k < 27; ++k)
        if (s.weight[k] != 0) y[s.node[k]] += value * s.weight[k];
    }
  }

  // Jacobi-preconditioned conjugate gradients from x = 0, for at most `iterations` steps or
  // until the residual falls by `tolerance`. Returns the steps taken.
  int solve(const std::vector<double>& b, std::vector<double>& x, int iterations, double tolerance,
            Progress& progress, const std::string& stage, double* relative_residual) const {
    const size_t n = size();
    x.assign(n, 0.0);
    std::vector<double> r = b, z(n), p(n), q(n);
    double rz = 0, bb = 0;
    for (size_t i = 0; i < n; ++i) {
      z[i] = r[i] / diagonal_[i];
      p[i] = z[i];
      rz += r[i] * z[i];
      bb += b[i] * b[i];
    }
    *relative_residual = bb > 0 ? 1.0 : 0.0;
    if (!(bb > 0)) return 0;
    int it = 0;
    for (; it < iterations; ++it) {
      progress.step(double(it) / iterations, stage.c_str());
      apply(p, q);
      double pq = 0;
      for (size_t i = 0; i < n; ++i) pq += p[i] * q[i];
      if (!(pq > 0)) break;
      const double alpha = rz / pq;
      double rr = 0, rz_next = 0;
      for (size_t i = 0; i < n; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        z[i] = r[i] / diagonal_[i];
        rr += r[i] * r[i];
        rz_next += r[i] * z[i];
      }
      *relative_residual = std::sqrt(rr / bb);
      if (*relative_residual < tolerance) {
        ++it;
        break;
      }
      const double beta = rz_next / rz;
      rz = rz_next;
      for (size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    return it;
  }

 private:
  const OctreeLayer& layer_;
  double width_;
  std::vector<Cluster> clusters_;
  std::vector<double> diagonal_;
};

// The value at a unit-cube point of the function with coefficients x[d] on the active nodes
// (x[d][n] for n < active_size()): the 27 splines of every depth down to the deepest node
// containing the point.
double evaluate(const PoissonOctree& tree, const std::vector<std::vector<double>>& x,
                const Vec3& p) {
  // The point's node coordinates at the finest depth; at depth d they are these >> (D - d).
  const int deepest = tree.max_depth;
  int cell[3];
  for (int axis = 0; axis < 3; ++axis)
    cell[axis] = std::clamp(int(std::floor(p[axis] * double(1 << deepest))), 0, (1 << deepest) - 1);
  double sum = 0;
  uint32_t n = 0, nb[27];
  for (int d = 1; d <= deepest; ++d) {
    const OctreeLayer& layer = tree.layers[size_t(d)];
    uint32_t block = 0;
    if (d > 1) {
      block = tree.layers[size_t(d) - 1].children[n];
      if (block == kNoNode) break;
    }
    const int shift = deepest - d;
    double w[3][3];
    uint32_t bits = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const int c = cell[axis] >> shift;
      bits |= uint32_t(c & 1) << axis;
      bspline2::weights(std::clamp(p[axis] * double(1 << d) - c, 0.0, 1.0), w[axis]);
    }
    n = 8 * block + bits;
    layer.neighbours27(n, nb);
    const std::vector<double>& coefficients = x[size_t(d)];
    int k = 0;
    for (int z = 0; z < 3; ++z)
      for (int y = 0; y < 3; ++y) {
        const double wyz = w[1][y] * w[2][z];
        for (int i = 0; i < 3; ++i, ++k)
          if (nb[k] < coefficients.size()) sum += w[0][i] * wyz * coefficients[nb[k]];
      }
  }
  return sum;
}

// Fills depth d of the extraction octree from the complete coefficients at that depth: the
// children of active nodes whose children are active, and the value at the centre of every
// other active node (a leaf). Returns the number of leaves.
size_t leaf_values(const PoissonOctree& tree, int d, const std::vector<double>& total,
                   LeafOctree& leaves) {
  const OctreeLayer& layer = tree.layers[size_t(d)];
  const size_t next_active_blocks =
      d < tree.max_depth ? tree.layers[size_t(d) + 1].active_blocks : 0;
  std::vector<uint32_t>& first = leaves.first_child[size_t(d)];
  std::vector<float>& value = leaves.value[size_t(d)];
  first.assign(layer.size(), kOctreeLeaf);
  value.assign(layer.size(), NAN);
  const double centre_weight[3] = {0.125, 0.75, 0.125};
  size_t count = 0;
  double local[6][6][6];
  for (uint32_t blk = 0; blk < layer.active_blocks; ++blk) {
    bool gathered = false;
    for (uint32_t c = 0; c < 8; ++c) {
      const uint32_t n = 8 * blk + c;
      const uint32_t block = layer.children[n];
      if (block != kNoNode && block < next_active_blocks) {
        first[n] = 8 * block;
        continue;
      }
      if (!gathered) gather_block(layer, blk, total, local), gathered = true;
      ++count;
      const int x = 2 + int(c & 1), y = 2 + int((c >> 1) & 1), z = 2 + int(c >> 2);
      double sum = 0;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            sum += centre_weight[dx + 1] * centre_weight[dy + 1] * centre_weight[dz + 1] *
                   local[z + dz][y + dy][x + dx];
      value[n] = float(sum);
    }
  }
  return count;
}

}  // namespace

std::vector<double> sample_areas(const std::vector<Vec3>& points, Progress& progress, int k) {
  std::vector<double> area(points.size(), 0.0);
  if (points.size() < 2) return area;
  const PointKdTree tree(points);
  // The k nearest of every point, queried in the tree's order (coherent memory).
  const size_t kk = std::min(points.size() - 1, size_t(std::max(1, k)));
  const std::vector<uint32_t> neighbours = self_knn(tree, kk, &progress);
  for (size_t i = 0; i < points.size(); ++i) {
    double farthest = 0;  // the k-th nearest (self_knn pads short lists with the last one)
    for (size_t j = 0; j < kk; ++j)
      farthest = std::max(farthest, (points[neighbours[i * kk + j]] - points[i]).squaredNorm());
    area[i] = M_PI * farthest / double(kk);
  }
  std::vector<double> sorted = area;
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const double cap = 8 * sorted[sorted.size() / 2];
  for (double& a : area) a = std::min(a, cap);
  return area;
}

HalfedgeMesh reconstruct_poisson(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                                 const PoissonParams& params, Progress& progress,
                                 PoissonReport* report) {
  if (points.size() < 4)
    throw InputError("Poisson reconstruction needs at least 4 points; this cloud has " +
                     std::to_string(points.size()));
  if (normals.size() != points.size())
    throw InputError("Poisson reconstruction needs one normal per point");
  if (params.depth < 2 || params.depth > 10)
    throw InputError("the Poisson depth must be between 2 and 10");
  if (!(params.samples_per_node > 0)) throw InputError("samples_per_node must be positive");
  if (!(params.density_trim >= 0 && params.density_trim < 1))
    throw InputError("density_trim must be in [0, 1)");
  for (const Vec3& p : points)
    if (!p.allFinite()) throw InputError("a point has a coordinate that is not a finite number");
  size_t zero_normals = 0;
  for (const Vec3& n : normals) zero_normals += !(n.squaredNorm() > 1e-24) || !n.allFinite();
  if (zero_normals == normals.size())
    throw InputError(
        "every normal is zero: Poisson reconstruction needs oriented normals (estimate them with "
        "points.normals)");

  const Clock::time_point start = Clock::now();
  PoissonReport r;
  ProgressStages stage(progress);
  const int depth = params.depth;

  // The unit cube around the points, `scale` times their longest side.
  const BoundingBox box = BoundingBox::of(points);
  const double extent = (box.max - box.min).maxCoeff();
  if (!(extent > 0)) throw InputError("the points all coincide: there is no surface to build");
  const double size = std::max(1.0, params.scale) * extent;
  const Vec3 corner = box.center() - Vec3::Constant(0.5 * size);
  std::vector<Vec3> unit(points.size());
  for (size_t i = 0; i < points.size(); ++i) unit[i] = (points[i] - corner) / size;

  // Each sample's area, and the depth where its node holds samples_per_node samples (between
  // two depths, its weight is shared by both, so the field has no seams between depths).
  stage(0.0, 0.05);
  progress.step(0, "sample density");
  std::vector<double> area = sample_areas(points, progress);
  for (double& a : area) a /= size * size;
  std::vector<Vec3> normal(points.size());
  double volume_sign = 0;
  {
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : unit) centroid += p;
    centroid /= double(unit.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const double length = normals[i].norm();
      normal[i] =
          length > 1e-12 && normals[i].allFinite() ? Vec3(normals[i] / length) : Vec3::Zero();
      volume_sign += area[i] * normal[i].dot(unit[i] - centroid);
    }
  }
  // By the divergence theorem, sum a n.(x - c) is three times the enclosed volume: negative
  // when the normals point inward, which the solve turns around.
  if (volume_sign < 0) {
    r.flipped = true;
    for (Vec3& n : normal) n = -n;
  }
  const int min_depth = std::min(2, depth);
  std::vector<OctreeSample> samples(points.size());
  std::vector<int> lower(points.size());
  std::vector<double> upper_share(points.size());
  double depth_sum = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const double ideal =
        area[i] > 0 ? -0.5 * std::log2(params.samples_per_node * area[i]) : double(depth);
    const double clamped = std::clamp(ideal, double(min_depth), double(depth));
    lower[i] = std::min(int(std::floor(clamped)), depth);
    upper_share[i] = lower[i] < depth ? clamped - lower[i] : 0.0;
    if (upper_share[i] < 1e-3) upper_share[i] = 0;
    samples[i] = {unit[i], lower[i] + (upper_share[i] > 0 ? 1 : 0)};
    r.deepest_splat = std::max(r.deepest_splat, samples[i].max_depth);
    depth_sum += clamped;
  }
  r.mean_splat_depth = depth_sum / double(points.size());

  stage(0.05, 0.12);
  std::vector<std::vector<uint32_t>> sample_node;
  const PoissonOctree tree = build_poisson_octree(
      samples, depth, std::min(params.full_depth, depth), &sample_node, progress);
  r.active_per_depth.assign(size_t(depth) + 1, 0);
  for (int d = 1; d <= depth; ++d) {
    const OctreeLayer& layer = tree.layers[size_t(d)];
    for (uint32_t n = 0; n < layer.size(); ++n) {
      (layer.active[n] ? r.active_nodes : r.ghost_nodes)++;
      r.active_per_depth[size_t(d)] += layer.active[n];
    }
  }
  r.seconds_tree = seconds_since(start);

  // The vector field: each normal with its area, spread over the 27 splines around it
  // (coefficients v = a n B / w^3, so that V integrates to a n), and the clusters of samples
  // that screen each depth.
  const Clock::time_point system_start = Clock::now();
  stage(0.12, 0.2);
  const auto L = [&](int d) -> const OctreeLayer& { return tree.layers[size_t(d)]; };
  std::vector<std::array<std::vector<double>, 3>> field(size_t(depth) + 1);
  std::vector<std::vector<Cluster>> clusters(size_t(depth) + 1);
  for (int d = 1; d <= depth; ++d) {
    progress.step(double(d - 1) / depth, "splatting the normals");
    const OctreeLayer& layer = L(d);
    for (auto& component : field[size_t(d)]) component.assign(layer.active_size(), 0.0);
    const double w = 1.0 / double(1 << d);
    std::vector<double> cluster_area(layer.size(), 0.0);
    std::vector<Vec3> cluster_centre(layer.size(), Vec3::Zero());
    for (size_t s = 0; s < samples.size(); ++s) {
      if ((s & 0x3FFF) == 0)
        progress.step((d - 1 + double(s) / double(samples.size())) / depth,
                      "splatting the normals");
      if (samples[s].max_depth < d) continue;
      const uint32_t n = sample_node[size_t(d)][s];
      cluster_area[n] += area[s];
      cluster_centre[n] += area[s] * unit[s];
      const double share =
          d == lower[s] ? 1 - upper_share[s] : (d == lower[s] + 1 ? upper_share[s] : 0);
      if (share <= 0) continue;
      const SplineSupport sup = support_at(layer, n, unit[s]);
      const double scale = share * area[s] / (w * w * w);
      for (int k = 0; k < 27; ++k) {
        if (sup.node[k] == kNoNode) continue;
        for (int axis = 0; axis < 3; ++axis)
          field[size_t(d)][size_t(axis)][sup.node[k]] += scale * sup.weight[k] * normal[s][axis];
      }
    }
    const double alpha = params.point_weight * double(1 << d);
    if (alpha > 0)
      for (uint32_t n = 0; n < layer.size(); ++n)
        if (cluster_area[n] > 0)
          clusters[size_t(d)].push_back(
              {support_at(layer, n, cluster_centre[n] / cluster_area[n]), alpha * cluster_area[n]});
  }
  // The divergence of the field against every spline, from the field at the same or finer
  // depths: computed where the field lives and restricted up the tree (the coarse splines are
  // sums of fine ones). Coarser field parts are added during the solve, by prolongation.
  std::vector<std::vector<double>> divergence(size_t(depth) + 1);
  for (int d = depth; d >= 1; --d) {
    progress.step(double(depth - d) / depth, "divergence");
    const OctreeLayer& layer = L(d);
    std::vector<double>& g = divergence[size_t(d)];
    if (d == depth) g.assign(layer.size(), 0.0);
    const double w2 = 1.0 / double(1 << (2 * d));
    const auto& v = field[size_t(d)];
    const Stencils& st = stencils();
    // Per block with field, scattered into its 6x6x6 neighbourhood, then added back.
    double local[6][6][6];
    for (uint32_t b = 0; b < layer.active_blocks; ++b) {
      bool any = false;
      for (uint32_t c = 0; c < 8 && !any; ++c)
        any = v[0][8 * b + c] != 0 || v[1][8 * b + c] != 0 || v[2][8 * b + c] != 0;
      if (!any) continue;
      std::fill(&local[0][0][0], &local[0][0][0] + 216, 0.0);
      for (uint32_t c = 0; c < 8; ++c) {
        const uint32_t p = 8 * b + c;
        const double vx = w2 * v[0][p], vy = w2 * v[1][p], vz = w2 * v[2][p];
        if (vx == 0 && vy == 0 && vz == 0) continue;
        const int x = 2 + int(c & 1), y = 2 + int((c >> 1) & 1), z = 2 + int(c >> 2);
        int i = 0;  // stencil index of o - p = d
        for (int dz = -2; dz <= 2; ++dz)
          for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx, ++i)
              local[z + dz][y + dy][x + dx] +=
                  vx * st.divergence[0][i] + vy * st.divergence[1][i] + vz * st.divergence[2][i];
      }
      const std::array<uint32_t, 27>& nb = layer.neighbour_blocks[b];
      for (int k = 0; k < 27; ++k) {
        if (nb[size_t(k)] == kNoNode) continue;
        const int bx = k % 3, by = (k / 3) % 3, bz = k / 9;
        for (uint32_t c = 0; c < 8; ++c)
          g[8 * nb[size_t(k)] + c] +=
              local[2 * bz + (c >> 2)][2 * by + ((c >> 1) & 1)][2 * bx + (c & 1)];
      }
    }
    if (d > 1) {
      divergence[size_t(d) - 1].assign(L(d - 1).size(), 0.0);
      restrict_to_coarser(layer, g, L(d - 1), divergence[size_t(d) - 1]);
    }
  }
  r.seconds_system = seconds_since(system_start);

  // Cascadic solve, coarse to fine: each depth's detail given everything coarser (Kazhdan and
  // Hoppe 2013, section 4.2). The coarser solution and field, upsampled to this depth, enter
  // the right-hand side through the same-depth stencils.
  const Clock::time_point solve_start = Clock::now();
  // The extraction's octree: the active tree, with the function at each leaf's centre (where
  // the splines of its depth and all coarser ones are the whole function), filled in as each
  // depth is solved so that only two depths of coefficients are kept at a time.
  LeafOctree leaves;
  leaves.origin = corner;
  leaves.size = size;
  leaves.first_child.assign(size_t(depth) + 1, {});
  leaves.value.assign(size_t(depth) + 1, {});
  leaves.first_child[0] = {0};
  leaves.value[0] = {NAN};
  std::vector<std::vector<double>> solution(size_t(depth) + 1), total(size_t(depth) + 1);
  std::array<std::vector<double>, 3> coarse_field;
  size_t done_nodes = 0;
  for (int d = 1; d <= depth; ++d) {
    const OctreeLayer& layer = L(d);
    const double w = 1.0 / double(1 << d);
    const double from = 0.2 + 0.6 * double(done_nodes) / double(r.active_nodes + r.ghost_nodes);
    done_nodes += layer.size();
    const double to = 0.2 + 0.6 * double(done_nodes) / double(r.active_nodes + r.ghost_nodes);
    stage(from, to);
    const std::string stage_name =
        "solving depth " + std::to_string(d) + " of " + std::to_string(depth);
    progress.step(0, stage_name.c_str());
    // The coarser solution and field at this depth.
    std::vector<double> upsampled(layer.size(), 0.0);
    std::array<std::vector<double>, 3> upsampled_field;
    for (auto& f : upsampled_field) f.assign(layer.size(), 0.0);
    if (d > 1) {
      std::array<std::vector<double>, 3> sum = coarse_field;
      for (int axis = 0; axis < 3; ++axis) {
        const std::vector<double>& v = field[size_t(d) - 1][size_t(axis)];
        for (size_t i = 0; i < v.size(); ++i) sum[size_t(axis)][i] += v[i];
      }
      prolong(L(d - 1), {&total[size_t(d) - 1], &sum[0], &sum[1], &sum[2]}, layer,
              {&upsampled, &upsampled_field[0], &upsampled_field[1], &upsampled_field[2]});
    }
    const size_t n = layer.active_size();
    std::vector<double> b(divergence[size_t(d)].begin(), divergence[size_t(d)].begin() + long(n));
    if (d > 1) {
      // The coarser field's divergence (d = o - p gathered from p = o + d: the mirrored
      // stencils), less the coarser solution's stiffness.
      for (int axis = 0; axis < 3; ++axis) {
        double mirrored[125];
        for (int i = 0; i < 125; ++i) mirrored[i] = stencils().divergence[axis][124 - i];
        apply_stencil(layer, mirrored, w * w, upsampled_field[size_t(axis)], b, true);
      }
      apply_stencil(layer, stencils().stiffness, -w, upsampled, b, true);
    }
    for (const Cluster& cluster : clusters[size_t(d)]) {
      const SplineSupport& sup = cluster.support;
      double coarse = 0;
      for (int k = 0; k < 27; ++k)
        if (sup.node[k] != kNoNode) coarse += sup.weight[k] * upsampled[sup.node[k]];
      const double pull = cluster.weight * (kSurfaceValue - coarse);
      for (int k = 0; k < 27; ++k)
        if (sup.node[k] < n) b[sup.node[k]] += pull * sup.weight[k];
    }
    const DepthSystem system(layer, std::move(clusters[size_t(d)]));
    double residual = 0;
    r.iterations += system.solve(b, solution[size_t(d)], params.iterations, params.tolerance,
                                 progress, stage_name, &residual);
    r.residual = residual;
    total[size_t(d)] = std::move(upsampled);
    for (size_t i = 0; i < n; ++i) total[size_t(d)][i] += solution[size_t(d)][i];
    coarse_field = std::move(upsampled_field);
    r.leaves += leaf_values(tree, d, total[size_t(d)], leaves);
    // What the next depths no longer need.
    if (d > 1) {
      std::vector<double>().swap(total[size_t(d) - 1]);
      for (auto& f : field[size_t(d) - 1]) std::vector<double>().swap(f);
    }
    std::vector<double>().swap(divergence[size_t(d)]);
  }
  r.seconds_solve = seconds_since(solve_start);

  // The surface is the level set at the samples' (area-weighted) mean value.
  const Clock::time_point extract_start = Clock::now();
  stage(0.8, 0.95);
  progress.step(0, "extraction");
  double value_sum = 0, area_sum = 0;
  for (size_t s = 0; s < samples.size(); ++s) {
    if ((s & 0x3FFF) == 0) progress.step(0.2 * double(s) / double(samples.size()), "extraction");
    value_sum += area[s] * evaluate(tree, solution, unit[s]);
    area_sum += area[s];
  }
  r.iso_value = area_sum > 0 ? value_sum / area_sum : kSurfaceValue;

  for (std::vector<float>& values : leaves.value)
    for (float& v : values) v = float(v - r.iso_value);
  leaves.field = [&](const Vec3& x) {
    return evaluate(tree, solution, (x - corner) / size) - r.iso_value;
  };
  DualMarchingCubesReport extraction;
  HalfedgeMesh mesh = dual_marching_cubes(leaves, progress, &extraction);
  r.non_manifold_repairs = extraction.build.non_manifold_edges +
                           extraction.build.non_manifold_vertices +
                           extraction.build.inconsistent_edges;
  r.seconds_extract = seconds_since(extract_start);

  // Trimming: faces where the sampling density is below the chosen quantile of the samples'
  // own densities are invented geometry (the far side of a single scan, a large hole).
  if (params.density_trim > 0) {
    const Clock::time_point trim_start = Clock::now();
    stage(0.95, 1.0);
    const TrimReport trim = trim_by_density(mesh, points, params.density_trim, progress);
    r.trimmed_faces = trim.removed_faces;
    r.non_manifold_repairs += trim.split_vertices;
    r.seconds_trim = seconds_since(trim_start);
  }
  if (report) *report = r;
  return mesh;
}

}  // namespace polylab
