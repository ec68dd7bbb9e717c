#include "core/registration/icp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/geometry/bbox.h"
#include "core/geometry/morton.h"
#include "core/parallel/parallel_for.h"

namespace polylab {

namespace {

struct Pair {
  uint32_t source, target;
  double distance2;
};

// The rotation exp([w]x) for a small rotation vector w (Rodrigues).
Eigen::Matrix3d rotation_from_vector(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Centroid and principal axes (columns, largest variance first) of points.
bool principal_frame(const std::vector<Vec3>& points, Vec3& centroid, Eigen::Matrix3d& axes) {
  centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= double(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) c += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(c);
  const Vec3 values = eigen.eigenvalues();  // ascending
  if (!(values[1] > 1e-9 * values[2])) return false;
  axes.col(0) = eigen.eigenvectors().col(2);
  axes.col(1) = eigen.eigenvectors().col(1);
  axes.col(2) = axes.col(0).cross(axes.col(1));
  return true;
}

// Points (and their normals, if any) in a Morton order, with each one's index in the input.
// ICP sorts both models so: consecutive searches for the sorted source walk the same part of
// the target's tree (a rigid motion keeps neighbours together), and the loops over the pairs
// read both models' arrays nearly in memory order instead of jumping through them, which on
// large scans cost more than the searches themselves.
struct SortedPoints {
  std::vector<Vec3> points, normals;  // normals: empty unless the input has one per point
  std::vector<uint32_t> original;     // per sorted point, its index in the input
};

SortedPoints morton_sorted(const std::vector<Vec3>& points, const std::vector<Vec3>& normals) {
  SortedPoints s;
  s.original = morton_order(points);
  s.points.reserve(points.size());
  for (const uint32_t i : s.original) s.points.push_back(points[i]);
  if (normals.size() == points.size()) {
    s.normals.reserve(points.size());
    for (const uint32_t i : s.original) s.normals.push_back(normals[i]);
  }
  return s;
}

}  // namespace

// The tree is built over the points in a Morton order, and the normals are put in that order
// before the member `normals` (declared after `tree`) takes them.
IcpTarget::IcpTarget(std::vector<Vec3> points, std::vector<Vec3> target_normals)
    : tree([&] {
        SortedPoints sorted = morton_sorted(points, target_normals);
        target_normals = std::move(sorted.normals);
        return std::move(sorted.points);
      }()),
      normals(std::move(target_normals)),
      size(BoundingBox::of(tree.points()).diagonal()) {}

namespace {

// ICP of a sorted source. Each search's result goes to its own slot and the sums run in the
// sorted order: the thread count changes no bit of the outcome. Coarse alignment runs it from
// several poses with one sorted source; on_iteration sees the source's own indices and order.
RigidTransform icp_sorted(const SortedPoints& sorted, const IcpTarget& target,
                          const RigidTransform& initial, const IcpParams& params,
                          Progress& progress, IcpReport* report) {
  const std::vector<Vec3>& source = sorted.points;
  const std::vector<Vec3>& source_normals = sorted.normals;
  if (source.size() < 3 || target.tree.size() < 3)
    throw InputError("ICP needs at least 3 points in each model");
  const bool plane = params.metric == IcpMetric::PointToPlane;
  if (plane && target.normals.size() != target.tree.size())
    throw InputError("point-to-plane ICP needs normals on the target (run points.normals)");
  const bool check_normals = source_normals.size() == source.size() &&
                             target.normals.size() == target.tree.size() &&
                             params.max_normal_angle < 180;
  const double min_cos = std::cos(params.max_normal_angle * M_PI / 180);
  const double reject2 = params.reject_distance * params.reject_distance;
  // An RMS this small (relative to the target's size) is exact alignment: converged.
  const double exact = 1e-9 * target.size;
  RigidTransform t = initial;
  IcpReport r;
  std::vector<Pair> pairs;
  std::vector<Vec3> moved(source.size());
  std::vector<uint32_t> nearest(source.size());
  std::vector<double> nearest_d2(source.size());
  const bool told = bool(params.on_iteration);
  std::vector<std::pair<uint32_t, uint32_t>> kept, rejected;  // for on_iteration
  std::vector<Vec3> moved_in_source_order;                    // for on_iteration
  StoppingParams stopping = params.stopping;
  stopping.max_iterations = params.max_iterations;
  stopping.exact = exact;
  StoppingRule rule(stopping);
  double adaptive_limit2 = INFINITY;
  std::vector<double> d2;  // the pairs' squared distances, for their median
  for (int it = 0;; ++it) {
    progress.step(double(it) / std::max(1, params.max_iterations), "closest points");
    // Correspondences from the current pose.
    pairs.clear();
    rejected.clear();
    // The nearest target points in parallel, each into its own slot; the pairs after, in order.
    parallel_for(source.size(), 2048, [&](size_t first, size_t last) {
      for (size_t n = first; n < last; ++n) {
        moved[n] = t.apply(source[n]);
        // From the second iteration on, last iteration's nearest point bounds the search.
        nearest[n] = it == 0 ? target.tree.nearest(moved[n], &nearest_d2[n])
                             : target.tree.nearest(moved[n], nearest[n], &nearest_d2[n]);
      }
    });
    // The serial loops run in chunks (serial_chunks), in order: a cold run in WebAssembly
    // then leaves baseline code after the first chunks, not after the whole alignment.
    serial_chunks(source.size(), kSerialChunk, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const uint32_t j = nearest[i];
        const double d2 = nearest_d2[i];
        if (d2 > reject2 ||
            (check_normals && (t.rotation * source_normals[i]).dot(target.normals[j]) < min_cos)) {
          if (told) rejected.emplace_back(uint32_t(i), j);
          continue;
        }
        pairs.push_back({uint32_t(i), j, d2});
      }
    });
    if (params.adaptive_rejection && pairs.size() > 3) {
      d2.resize(pairs.size());
      for (size_t k = 0; k < pairs.size(); ++k) d2[k] = pairs[k].distance2;
      std::nth_element(d2.begin(), d2.begin() + long(d2.size() / 2), d2.end());
      // Never widened again: a limit that follows the median up and down lets pairs in and out
      // every iteration, and the RMS wanders instead of settling.
      adaptive_limit2 = std::min(adaptive_limit2, std::max(9 * d2[d2.size() / 2], exact * exact));
      const double limit2 = adaptive_limit2;
      auto far = [&](const Pair& p) { return p.distance2 > limit2; };
      if (told)
        for (const Pair& p : pairs)
          if (far(p)) rejected.emplace_back(p.source, p.target);
      pairs.erase(std::remove_if(pairs.begin(), pairs.end(), far), pairs.end());
    }
    if (params.trim_fraction > 0 && !pairs.empty()) {
      const size_t keep = std::max<size_t>(
          3, size_t(std::llround((1 - params.trim_fraction) * double(pairs.size()))));
      if (keep < pairs.size()) {
        std::nth_element(pairs.begin(), pairs.begin() + long(keep), pairs.end(),
                         [](const Pair& a, const Pair& b) { return a.distance2 < b.distance2; });
        if (told)
          for (size_t k = keep; k < pairs.size(); ++k)
            rejected.emplace_back(pairs[k].source, pairs[k].target);
        pairs.resize(keep);
      }
    }
    if (pairs.size() < 3)
      throw InputError(
          "ICP found fewer than 3 corresponding pairs: the models do not overlap "
          "(align them roughly first, or raise the rejection distance)");
    double sum = 0;
    serial_chunks(pairs.size(), kSerialChunk, [&](size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) {
        const Pair& p = pairs[k];
        sum += plane ? std::pow((moved[p.source] - target.tree.points()[p.target])
                                    .dot(target.normals[p.target]),
                                2)
                     : p.distance2;
      }
    });
    const double rms = std::sqrt(sum / double(pairs.size()));
    r.rms.push_back(rms);
    r.pairs = pairs.size();
    r.final_rms = rms;
    if (told) {
      // The lists hold sorted indices until here; on_iteration gets the caller's.
      kept.clear();
      for (const Pair& p : pairs) kept.emplace_back(p.source, p.target);
      for (auto* list : {&kept, &rejected})
        for (auto& pair : *list) pair.first = sorted.original[pair.first];
      moved_in_source_order.resize(moved.size());
      for (size_t i = 0; i < moved.size(); ++i)
        moved_in_source_order[sorted.original[i]] = moved[i];
      params.on_iteration({it, rms, &t, &moved_in_source_order, &kept, &rejected});
    }
    if (rule.observe(rms) != StopReason::Running) {
      r.stopped = rule.reason();
      r.iterations = rule.iterations();
      break;
    }
    // One update, composed onto the current transform.
    RigidTransform step;
    if (plane) {
      // Minimize sum ((q - p') . n - (w x p') . n - u . n)^2 over the small rotation w and the
      // translation u: a 6x6 normal system.
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
      serial_chunks(pairs.size(), kSerialChunk, [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) {
          const Pair& p = pairs[k];
          const Vec3& q = target.tree.points()[p.target];
          const Vec3& n = target.normals[p.target];
          const Vec3& x = moved[p.source];
          Eigen::Matrix<double, 6, 1> a;
          a << x.cross(n), n;
          A += a * a.transpose();
          b += a * (q - x).dot(n);
        }
      });
      const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
      if (!x.allFinite())
        throw InputError("ICP: the pairs do not constrain the pose (a plane or a line?)");
      step.rotation = rotation_from_vector(x.head<3>());
      step.translation = x.tail<3>();
    } else {
      std::vector<Vec3> from, to;
      from.reserve(pairs.size());
      to.reserve(pairs.size());
      for (const Pair& p : pairs) {
        from.push_back(moved[p.source]);
        to.push_back(target.tree.points()[p.target]);
      }
      step = absolute_orientation(from, to, params.with_scale);
    }
    t = step.after(t);
  }
  if (report) *report = r;
  return t;
}

}  // namespace

RigidTransform icp(const std::vector<Vec3>& source, const std::vector<Vec3>& source_normals,
                   const IcpTarget& target, const RigidTransform& initial, const IcpParams& params,
                   Progress& progress, IcpReport* report) {
  return icp_sorted(morton_sorted(source, source_normals), target, initial, params, progress,
                    report);
}

RigidTransform coarse_alignment(const std::vector<Vec3>& source,
                                const std::vector<Vec3>& source_normals, const IcpTarget& target,
                                const IcpParams& params, Progress& progress,
                                IcpReport* best_report) {
  Vec3 cs, ct;
  Eigen::Matrix3d as, at;
  if (source.size() < 3 || !principal_frame(source, cs, as) ||
      !principal_frame(target.tree.points(), ct, at))
    throw InputError(
        "coarse alignment needs point sets that span a plane or a volume (these are "
        "collinear or too small)");
  IcpParams refine = params;
  refine.max_iterations = std::min(params.max_iterations, 20);
  // The flips are compared by their RMS over all pairs: with outliers dropped by the median, a
  // wrong flip that fits a small part well would win.
  refine.adaptive_rejection = false;
  RigidTransform best;
  double best_rms = INFINITY;
  const SortedPoints sorted = morton_sorted(source, source_normals);
  const double signs[4][2] = {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (int k = 0; k < 4; ++k) {
    progress.set_range(0.25 * k, 0.25 * (k + 1));
    Eigen::Matrix3d flipped = at;
    flipped.col(0) *= signs[k][0];
    flipped.col(1) *= signs[k][1];
    flipped.col(2) = flipped.col(0).cross(flipped.col(1));
    RigidTransform start;
    start.rotation = flipped * as.transpose();
    start.translation = ct - start.rotation * cs;
    IcpReport report;
    RigidTransform t;
    try {
      t = icp_sorted(sorted, target, start, refine, progress, &report);
    } catch (const InputError&) {
      continue;  // this pose has no overlap; another will
    }
    if (report.final_rms < best_rms) {
      best_rms = report.final_rms;
      best = t;
      if (best_report) *best_report = report;
    }
  }
  if (!std::isfinite(best_rms))
    throw InputError("coarse alignment found no pose where the models overlap");
  progress.set_range(0, 1);
  return best;
}

}  // namespace polylab
