// Closest point on a triangle (Ericson, Real-Time Collision Detection, sec. 5.1.5): the
// Voronoi-region test that never divides by a zero-area triangle's area.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace polylab {

/// Where on a triangle its closest point lies: at a corner, on an edge, or inside.
enum class TriangleFeature { A, B, C, AB, BC, CA, Face };

/// The point of triangle (a, b, c) closest to p, and (when `feature` is given) the feature it
/// lies on, decided by the Voronoi regions rather than by rounded coordinates. Degenerate
/// triangles (segments, points) are handled: the result is then on the degenerate shape (and
/// the feature one of its edges).
inline Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                 TriangleFeature* feature = nullptr) {
  TriangleFeature unused;
  TriangleFeature& f = feature ? *feature : unused;
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return f = TriangleFeature::A, a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return f = TriangleFeature::B, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double denom = d1 - d3;
    f = TriangleFeature::AB;
    return denom > 0 ? Eigen::Vector3d(a + (d1 / denom) * ab) : a;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return f = TriangleFeature::C, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double denom = d2 - d6;
    f = TriangleFeature::CA;
    return denom > 0 ? Eigen::Vector3d(a + (d2 / denom) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double denom = (d4 - d3) + (d5 - d6);
    f = TriangleFeature::BC;
    return denom > 0 ? Eigen::Vector3d(b + ((d4 - d3) / denom) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {
    // Degenerate: the closest of the three edges.
    auto on_segment = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& t) {
      const Eigen::Vector3d d = t - s;
      const double len2 = d.squaredNorm();
      const double u = len2 > 0 ? std::clamp((p - s).dot(d) / len2, 0.0, 1.0) : 0.0;
      return Eigen::Vector3d(s + u * d);
    };
    Eigen::Vector3d best = on_segment(a, b);
    f = TriangleFeature::AB;
    const Eigen::Vector3d on_bc = on_segment(b, c), on_ca = on_segment(c, a);
    if ((on_bc - p).squaredNorm() < (best - p).squaredNorm()) best = on_bc, f = TriangleFeature::BC;
    if ((on_ca - p).squaredNorm() < (best - p).squaredNorm()) best = on_ca, f = TriangleFeature::CA;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  f = TriangleFeature::Face;
  return a + ab * v + ac * w;
}

}  // namespace polylab
