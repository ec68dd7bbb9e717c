// Axis-aligned bounding box.
#pragma once

#include <Eigen/Core>
#include <limits>

namespace polylab {

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  bool is_empty() const { return !(min.x() <= max.x()); }
  void add(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void add(const BoundingBox& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  Eigen::Vector3d size() const {
    return is_empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(max - min);
  }
  /// The box of a set of points.
  template <class Points>
  static BoundingBox of(const Points& points) {
    BoundingBox b;
    for (const auto& p : points) b.add(p);
    return b;
  }
  /// Length of the diagonal; 0 for an empty box. Ratios in parameters are fractions of it.
  double diagonal() const { return is_empty() ? 0.0 : (max - min).norm(); }
};

}  // namespace polylab
