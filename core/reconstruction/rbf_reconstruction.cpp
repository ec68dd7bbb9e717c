#include "core/reconstruction/rbf_reconstruction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>

#include "core/geometry/random.h"
#include "core/isosurface/marching_cubes.h"
#include "core/parallel/parallel_for.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/point_distance.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

struct Fit {
  std::vector<Vec3> centres;
  Eigen::VectorXd weights;  // m kernel weights, then a, b.x, b.y, b.z
  bool cubic = true;
  double kernel(double r) const { return cubic ? r * r * r : r; }
  double operator()(const Vec3& x) const {
    double f = weights[Eigen::Index(centres.size())];
    for (int d = 0; d < 3; ++d) f += weights[Eigen::Index(centres.size()) + 1 + d] * x[d];
    for (size_t i = 0; i < centres.size(); ++i)
      f += weights[Eigen::Index(i)] * kernel((x - centres[i]).norm());
    return f;
  }
};

Fit solve(const std::vector<Vec3>& x, const std::vector<double>& value,
          const std::vector<uint32_t>& chosen, bool cubic) {
  const Eigen::Index m = Eigen::Index(chosen.size());
  Fit fit;
  fit.cubic = cubic;
  for (uint32_t c : chosen) fit.centres.push_back(x[c]);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m + 4, m + 4);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m + 4);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < i; ++j)
      A(i, j) = A(j, i) = fit.kernel((fit.centres[size_t(i)] - fit.centres[size_t(j)]).norm());
    A(i, m) = A(m, i) = 1;
    for (int d = 0; d < 3; ++d) A(i, m + 1 + d) = A(m + 1 + d, i) = fit.centres[size_t(i)][d];
    b[i] = value[chosen[size_t(i)]];
  }
  fit.weights = A.partialPivLu().solve(b);
  return fit;
}

// A partition of unity of local fits (Ohtake et al. 2003; Tobor, Reuter and Schlick 2004):
// balls over the occupied cells of a grid, each with a small dense RBF fit to the constraints
// inside it, blended by Wendland weights (1 - r)^4 (4 r + 1). Cost grows linearly with the
// points, and each fit sees only its neighbourhood.
struct LocalFit {
  Vec3 centre;
  double radius;
  Fit fit;
};

struct Partition {
  std::vector<LocalFit> fits;
  std::unique_ptr<PointKdTree> centres;
  double largest_radius = 0;
  /// The blended value at x, or NaN where no ball reaches.
  double operator()(const Vec3& x, std::vector<uint32_t>& scratch) const {
    centres->radius(x, largest_radius, scratch);
    double sum = 0, weight = 0;
    for (uint32_t i : scratch) {
      const LocalFit& local = fits[i];
      const double r = (x - local.centre).norm() / local.radius;
      if (r >= 1) continue;
      const double w = std::pow(1 - r, 4) * (4 * r + 1);
      sum += w * local.fit(x);
      weight += w;
    }
    return weight > 0 ? sum / weight : NAN;
  }
};

Partition fit_partition(const std::vector<Vec3>& points, double spacing, const std::vector<Vec3>& x,
                        const std::vector<double>& value, const PointKdTree& tree,
                        const BoundingBox& box, double band, bool cubic, Progress& progress) {
  constexpr size_t kPointsPerCell = 15, kMinPoints = 12, kMaxPoints = 60;
  const double cell = std::sqrt(double(kPointsPerCell) * 0.5 * std::sqrt(3.0)) * spacing;
  std::vector<Vec3> centres;
  {
    std::vector<uint64_t> occupied;
    for (const Vec3& p : points) {
      const Vec3 c = ((p - box.min) / cell).array().floor();
      occupied.push_back((uint64_t(c.x()) << 42) | (uint64_t(c.y()) << 21) | uint64_t(c.z()));
    }
    std::sort(occupied.begin(), occupied.end());
    occupied.erase(std::unique(occupied.begin(), occupied.end()), occupied.end());
    for (uint64_t key : occupied) {
      const Vec3 c(double(key >> 42), double((key >> 21) & 0x1FFFFF), double(key & 0x1FFFFF));
      centres.push_back(box.min + cell * (c + Vec3::Constant(0.5)));
    }
  }
  Partition partition;
  partition.fits.resize(centres.size());
  // The local fits are independent: each chunk of cells solves its own, into its own slots.
  ProgressStages stage(progress);
  stage(0, 0.6);
  parallel_for(
      centres.size(), 16,
      [&](size_t begin, size_t end) {
        std::vector<uint32_t> inside, chosen;
        for (size_t c = begin; c < end; ++c) {
          // The cell's corners and the evaluation band beyond them: every node near a point
          // is inside some ball.
          double radius = 0.5 * std::sqrt(3.0) * cell + 1.05 * band;
          for (int grow = 0; grow < 6; ++grow, radius *= 1.5) {
            tree.radius(centres[c], radius, inside);
            if (inside.size() >= kMinPoints) break;
          }
          // At most kMaxPoints points, evenly taken; each with its on- and off-surface
          // constraints.
          std::sort(inside.begin(), inside.end());
          const size_t step = (inside.size() + kMaxPoints - 1) / kMaxPoints;
          chosen.clear();
          for (size_t i = 0; i < inside.size(); i += std::max<size_t>(1, step))
            for (uint32_t k = 0; k < 3; ++k) chosen.push_back(3 * inside[i] + k);
          partition.fits[c] = {centres[c], radius, solve(x, value, chosen, cubic)};
        }
      },
      &progress, "local RBF fits");
  for (const LocalFit& fit : partition.fits)
    partition.largest_radius = std::max(partition.largest_radius, fit.radius);
  partition.centres = std::make_unique<PointKdTree>(std::move(centres));
  return partition;
}

}  // namespace

HalfedgeMesh reconstruct_rbf(const std::vector<Vec3>& points, const std::vector<Vec3>& normals,
                             const RbfParams& params, Progress& progress, RbfReport* report) {
  if (points.size() < 10) throw InputError("RBF reconstruction needs at least 10 points");
  if (normals.size() != points.size()) throw InputError("RBF reconstruction needs normals");
  const BoundingBox box = BoundingBox::of(points);
  const double diagonal = box.diagonal();
  const double tolerance = params.tolerance > 0 ? params.tolerance : 1e-3 * diagonal;
  const bool cubic = params.kernel == RbfKernel::Cubic;

  // Constraints: each point at 0, and off-surface points at +-eps along its normal, eps
  // halved until the point itself stays the nearest sample (Carr et al., section 3.2).
  const PointKdTree tree(points);
  std::vector<Vec3> x;
  std::vector<double> value;
  const double eps0 = 0.01 * diagonal;
  for (size_t i = 0; i < points.size(); ++i) {
    x.push_back(points[i]);
    value.push_back(0);
    for (double sign : {1.0, -1.0}) {
      double eps = eps0;
      for (int tries = 0; tries < 6; ++tries, eps *= 0.5)
        if (tree.nearest(points[i] + sign * eps * normals[i]) == i) break;
      x.push_back(points[i] + sign * eps * normals[i]);
      value.push_back(sign * eps);
    }
  }
  const size_t total = x.size();
  const size_t budget = std::min(total, size_t(std::max(10, params.max_centres)));
  RbfReport r;
  r.constraints = total;
  // The Poisson surface that closes the field where the RBF is not evaluated (see below), and
  // a grid over both.
  ProgressStages stage(progress);
  stage(0, 0.1);
  const HalfedgeMesh closing = closing_surface(points, normals, params.resolution, progress);
  stage(0.1, 1);
  ScalarGrid grid = closing_grid(points, closing, params.resolution, 3);
  const double spacing = mean_point_spacing(tree);
  const double band = distance_band(spacing, grid.cell);
  const std::vector<char> near = nodes_near_points(points, grid, band);
  // The function near the points; elsewhere the signed distance to the Poisson surface,
  // blended in at the band's edge, so that the surface is closed and its sign consistent
  // wherever the band is open (a single scan, holes) or thinner than a cell.
  auto fill_grid = [&](const std::function<double(const Vec3&)>& f) {
    stage(0.6, 0.8);
    for_each_node(grid, progress, "evaluating the RBF", [&](int i, int j, int k, size_t n) {
      grid.values[n] = near[n] ? float(f(grid.node(i, j, k))) : NAN;
    });
    for (float& v : grid.values)  // a ball's edge may leave a node without a value
      if (!std::isfinite(v)) v = NAN;
    stage(0.8, 0.95);
    close_with_surface(grid, closing, points, band, progress);
    stage(0.95, 1.0);
  };
  if (points.size() > size_t(params.max_points_global)) {
    const Partition partition =
        fit_partition(points, spacing, x, value, tree, box, band, cubic, progress);
    std::vector<uint32_t> scratch;
    r.centres = 0;
    for (const LocalFit& local : partition.fits) r.centres += local.fit.centres.size();
    r.local_fits = partition.fits.size();
    r.fits = int(partition.fits.size());
    for (size_t i = 0; i < total; i += 7) {  // residuals on a sample of the constraints
      const double f = partition(x[i], scratch);
      if (!std::isnan(f)) r.max_residual = std::max(r.max_residual, std::abs(f - value[i]));
    }
    fill_grid([&](const Vec3& q) {
      thread_local std::vector<uint32_t> own;  // the grid's slices run on several threads
      return partition(q, own);
    });
    HalfedgeMesh mesh = marching_cubes(grid, MarchingCubesParams{}, progress);
    if (report) *report = r;
    return mesh;
  }

  // Start from an even spread of on- and off-surface constraints.
  std::vector<uint32_t> order(total);
  std::iota(order.begin(), order.end(), 0u);
  Random rng(7);
  for (size_t i = 0; i + 1 < total; ++i)
    std::swap(order[i], order[i + size_t(rng.below(total - i))]);
  std::vector<uint32_t> chosen(order.begin(), order.begin() + long(std::min(budget, size_t(300))));
  std::vector<char> is_centre(total, 0);
  for (uint32_t c : chosen) is_centre[c] = 1;
  Fit fit;
  std::vector<double> residual(total);
  for (;;) {
    progress.step(0.6 * double(chosen.size()) / double(budget), "fitting the RBF");
    fit = solve(x, value, chosen, cubic);
    ++r.fits;
    double worst = 0;
    for (size_t i = 0; i < total; ++i) {
      if ((i & 0x3FF) == 0)
        progress.step(0.6 * double(chosen.size()) / double(budget), "residuals");
      residual[i] = std::abs(fit(x[i]) - value[i]);
      worst = std::max(worst, residual[i]);
    }
    r.max_residual = worst;
    if (worst <= tolerance || chosen.size() >= budget) break;
    // Add the worst-fitted constraints: as many as there are centres (doubling), within budget.
    std::vector<uint32_t> candidates;
    for (uint32_t i = 0; i < total; ++i)
      if (!is_centre[i] && residual[i] > tolerance) candidates.push_back(i);
    const size_t add = std::min({candidates.size(), chosen.size(), budget - chosen.size()});
    std::partial_sort(candidates.begin(), candidates.begin() + long(add), candidates.end(),
                      [&](uint32_t a, uint32_t b) { return residual[a] > residual[b]; });
    for (size_t i = 0; i < add; ++i) {
      chosen.push_back(candidates[i]);
      is_centre[candidates[i]] = 1;
    }
  }
  r.centres = chosen.size();

  // Evaluate near the points only, then extract.
  fill_grid([&](const Vec3& q) { return fit(q); });
  HalfedgeMesh mesh = marching_cubes(grid, MarchingCubesParams{}, progress);
  if (report) *report = r;
  return mesh;
}

}  // namespace polylab
