// The plane points lie closest to, by principal component analysis: for projecting a point set
// to 2D (hulls, Delaunay triangulations of scans and terrains).
#pragma once

#include <vector>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct PlaneFrame {
  Vec3 origin = Vec3::Zero();
  Vec3 u = Vec3::UnitX(), v = Vec3::UnitY();  // orthonormal axes in the plane
  Vec3 normal = Vec3::UnitZ();                // u x v

  // Written out, in one order of sums: a library's dot product may group them differently
  // when vectorized natively than in wasm, and the projected points must be the same bits.
  Vec2 project(const Vec3& p) const {
    const double x = p.x() - origin.x(), y = p.y() - origin.y(), z = p.z() - origin.z();
    return {(u.x() * x + u.y() * y) + u.z() * z, (v.x() * x + v.y() * y) + v.z() * z};
  }
  Vec3 lift(const Vec2& q) const { return origin + q.x() * u + q.y() * v; }
};

/// The mean of the points and the axes of their covariance: u the direction of most spread,
/// the normal of least.
PlaneFrame best_fit_plane(const std::vector<Vec3>& points);

}  // namespace polylab
