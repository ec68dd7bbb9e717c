#include "core/registration/rigid_transform.h"

#include <Eigen/SVD>
#include <cmath>

#include "core/error.h"

namespace polylab {

RigidTransform RigidTransform::after(const RigidTransform& first) const {
  RigidTransform t;
  t.rotation = rotation * first.rotation;
  t.scale = scale * first.scale;
  t.translation = scale * (rotation * first.translation) + translation;
  return t;
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform t;
  t.rotation = rotation.transpose();
  t.scale = 1 / scale;
  t.translation = -(t.scale * (t.rotation * translation));
  return t;
}

std::vector<double> RigidTransform::matrix() const {
  std::vector<double> m(16, 0.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[size_t(4 * r + c)] = scale * rotation(r, c);
    m[size_t(4 * r + 3)] = translation[r];
  }
  m[15] = 1;
  return m;
}

double RigidTransform::rotation_angle_degrees() const {
  const double c = std::clamp((rotation.trace() - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

RigidTransform absolute_orientation(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                    bool with_scale) {
  if (from.size() != to.size())
    throw InputError("absolute orientation needs as many target points as source points");
  if (from.size() < 3)
    throw InputError("an alignment needs at least 3 point pairs; " + std::to_string(from.size()) +
                     " given");
  const double n = double(from.size());
  Vec3 mf = Vec3::Zero(), mt = Vec3::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    mf += from[i];
    mt += to[i];
  }
  mf /= n;
  mt /= n;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    covariance += (to[i] - mt) * (from[i] - mf).transpose();
    variance += (from[i] - mf).squaredNorm();
  }
  covariance /= n;
  variance /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3 sigma = svd.singularValues();
  if (!(sigma[1] > 1e-12 * std::max(sigma[0], 1e-300)))
    throw InputError(
        "the point pairs are collinear (or all the same point): the rotation about "
        "their line is undetermined; pick points that span a triangle");
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
  RigidTransform t;
  t.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  t.scale = with_scale ? (sigma.asDiagonal() * s).trace() / variance : 1.0;
  t.translation = mt - t.scale * (t.rotation * mf);
  return t;
}

void transform_mesh(HalfedgeMesh& mesh, const RigidTransform& t) {
  for (Vec3& p : mesh.positions()) p = t.apply(p);
  if (auto n = mesh.get_vertex_property<Vec3>("v:normal"))
    for (Vec3& v : n.vector()) v = (t.rotation * v).normalized();
}

}  // namespace polylab
