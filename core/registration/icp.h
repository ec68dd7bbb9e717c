// Iterative closest point registration (Besl and McKay 1992; Chen and Medioni 1992):
// correspondences by nearest neighbour in the target, pairs rejected beyond a distance, by
// incompatible normals, or as the worst fraction (trimmed ICP, Chetverikov et al. 2002, for
// partial overlap); each step solved in closed form (point-to-point: absolute orientation)
// or as linearized least squares (point-to-plane, Low 2004).
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/geometry/stopping_rule.h"
#include "core/registration/rigid_transform.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

enum class IcpMetric { PointToPoint, PointToPlane };

/// One iteration as ICP saw it, before its update (for a trace).
struct IcpIteration {
  int iteration = 0;
  double rms = 0;
  const RigidTransform* pose = nullptr;
  const std::vector<Vec3>* moved = nullptr;  // the source points at the pose
  /// (source, target) index pairs: those used, and those rejected (distance, normals, trim).
  const std::vector<std::pair<uint32_t, uint32_t>>* kept = nullptr;
  const std::vector<std::pair<uint32_t, uint32_t>>* rejected = nullptr;
};

struct IcpParams {
  IcpMetric metric = IcpMetric::PointToPlane;
  int max_iterations = 50;
  /// Fraction of the pairs, the farthest, dropped each iteration (0: none; about 1 - overlap).
  double trim_fraction = 0;
  double reject_distance = INFINITY;  // pairs farther apart are dropped (model units)
  /// Drops the pairs farther apart than 3 times the median pair's distance, each iteration
  /// (Zhang 1994's adaptive threshold, on the median for robustness): partial overlap with no
  /// distance or fraction to guess. Where the models overlap fully it drops only the far tail.
  bool adaptive_rejection = false;
  double max_normal_angle = 60;  // degrees; pairs whose normals differ more are dropped
  /// When to stop, on the RMS (core/geometry/stopping_rule.h); max_iterations above is its
  /// cap, and an RMS below 1e-9 of the target's size is exact alignment.
  StoppingParams stopping;
  bool with_scale = false;  // point-to-point only: a uniform scale too
  /// Told of every iteration (a trace); the rejected pairs are gathered only when set.
  std::function<void(const IcpIteration&)> on_iteration;
};

struct IcpReport {
  std::vector<double> rms;  // per iteration, over the kept pairs, before its update
  int iterations = 0;
  double final_rms = 0;  // over the kept pairs at the result
  size_t pairs = 0;      // kept at the last iteration
  StopReason stopped = StopReason::Running;
  bool converged() const { return stopped == StopReason::Converged; }
};

/// The target side: points, optional normals (needed by point-to-plane), and their tree. The
/// points are kept in a Morton order, not the caller's (for coherent memory access): the
/// target indices of IcpIteration's pairs refer to tree.points().
struct IcpTarget {
  explicit IcpTarget(std::vector<Vec3> points, std::vector<Vec3> normals = {});
  PointKdTree tree;
  std::vector<Vec3> normals;
  double size = 0;  // the diagonal of its bounding box
};

/// The transform that aligns `source` to the target, starting from `initial`.
/// InputError for fewer than 3 source or target points, point-to-plane without target
/// normals, or no pairs left after rejection (no overlap). O(iterations n log m).
RigidTransform icp(const std::vector<Vec3>& source, const std::vector<Vec3>& source_normals,
                   const IcpTarget& target, const RigidTransform& initial, const IcpParams& params,
                   Progress& progress, IcpReport* report = nullptr);

/// A coarse alignment: centroids matched, principal axes aligned in each of the four proper
/// sign combinations, each refined by a short ICP; the one with the lowest RMS wins.
/// InputError when either set is collinear (no principal frame).
/// `report` receives the winning candidate's ICP run.
RigidTransform coarse_alignment(const std::vector<Vec3>& source,
                                const std::vector<Vec3>& source_normals, const IcpTarget& target,
                                const IcpParams& params, Progress& progress,
                                IcpReport* report = nullptr);

}  // namespace polylab
