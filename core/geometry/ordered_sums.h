// Dot products and squared lengths summed in one written order. Eigen may group a Vec3's sums
// differently when it vectorizes natively than with wasm's SIMD, and where a sum decides
// something (a radius against alpha, a farthest point, a k-th distance) the CLI and the
// browser must round it alike.
#pragma once

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

inline double ordered_dot(const Vec3& a, const Vec3& b) {
  return (a.x() * b.x() + a.y() * b.y()) + a.z() * b.z();
}

inline double ordered_norm2(const Vec3& a) {
  return ordered_dot(a, a);
}

inline double ordered_distance2(const Vec3& a, const Vec3& b) {
  const double x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
  return (x * x + y * y) + z * z;
}

}  // namespace polylab
