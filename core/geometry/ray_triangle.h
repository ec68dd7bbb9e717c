// Where a ray meets a triangle (Moller and Trumbore 1997, "Fast, minimum storage ray-triangle
// intersection"): one function for every structure that casts rays (the BVH, the BSP tree).
#pragma once

#include <cmath>
#include <limits>

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// The parameter t > 0 at which origin + t * direction crosses triangle (a, b, c), edges and
/// corners included; infinity when it misses or runs parallel to it.
inline double ray_triangle(const Vec3& origin, const Vec3& direction, const Vec3& a, const Vec3& b,
                           const Vec3& c) {
  constexpr double miss = std::numeric_limits<double>::infinity();
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 p = direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return miss;
  const double inv = 1 / det;
  const Vec3 s = origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return miss;
  const Vec3 q = s.cross(e1);
  const double v = direction.dot(q) * inv;
  if (v < 0 || u + v > 1) return miss;
  const double t = e2.dot(q) * inv;
  return t > 0 ? t : miss;
}

}  // namespace polylab
