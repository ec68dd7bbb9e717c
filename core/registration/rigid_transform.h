// Rigid (optionally uniformly scaled) transforms, and the closed-form absolute orientation of
// corresponding point pairs (Umeyama 1991; Horn 1987): the rotation from the SVD of the
// cross-covariance, with the reflection case corrected.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct RigidTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
  double scale = 1;
  Vec3 apply(const Vec3& p) const { return scale * (rotation * p) + translation; }
  /// this after `first`: x -> this(first(x)).
  RigidTransform after(const RigidTransform& first) const;
  RigidTransform inverse() const;
  /// Row-major 4x4 matrix.
  std::vector<double> matrix() const;
  double rotation_angle_degrees() const;
};

/// The transform T minimizing sum |T(from_i) - to_i|^2 (rotation, translation and, if
/// `with_scale`, a uniform scale). InputError for fewer than 3 pairs or pairs that are all
/// collinear (the rotation about their line is undetermined).
RigidTransform absolute_orientation(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                                    bool with_scale = false);

/// Applies T to a mesh or cloud in place: positions, and normals (v:normal) rotated.
void transform_mesh(HalfedgeMesh& mesh, const RigidTransform& t);

}  // namespace polylab
