#include "core/geometry/best_fit_plane.h"

#include <Eigen/Eigenvalues>

namespace polylab {

PlaneFrame best_fit_plane(const std::vector<Vec3>& points) {
  PlaneFrame frame;
  if (points.empty()) return frame;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues ascending: the normal has the least spread.
  frame.origin = mean;
  frame.normal = solver.eigenvectors().col(0);
  frame.u = solver.eigenvectors().col(2);
  frame.v = frame.normal.cross(frame.u);
  return frame;
}

}  // namespace polylab
