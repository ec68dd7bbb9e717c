#include "core/measures/quality.h"

#include <cmath>
#include <limits>

namespace polylab {

double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
  const double area = 0.5 * (b - a).cross(c - a).norm();
  if (!(area > 0)) return std::numeric_limits<double>::infinity();
  const double s = 0.5 * (la + lb + lc);
  const double inradius = area / s, circumradius = la * lb * lc / (4 * area);
  return circumradius / (2 * inradius);
}

double triangle_min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, w = r - p;
    return std::atan2(u.cross(w).norm(), u.dot(w));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)}) * 180 / M_PI;
}

QualityReport mesh_quality(const HalfedgeMesh& mesh) {
  QualityReport q;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  q.face_min_angle.assign(mesh.faces_size(), nan);
  q.face_aspect_ratio.assign(mesh.faces_size(), nan);
  q.min_angle_histogram.assign(10, 0);
  q.valence_histogram.assign(13, 0);
  q.min_angle = 180;
  double sum = 0;
  size_t triangles = 0;
  for (FaceId f : mesh.faces()) {
    const HalfedgeId h0 = mesh.halfedge(f), h1 = mesh.next(h0), h2 = mesh.next(h1);
    if (mesh.next(h2) != h0) continue;
    const Vec3 &a = mesh.position(mesh.to_vertex(h2)), &b = mesh.position(mesh.to_vertex(h0)),
               &c = mesh.position(mesh.to_vertex(h1));
    const double angle = triangle_min_angle(a, b, c), ratio = triangle_aspect_ratio(a, b, c);
    q.face_min_angle[f.idx()] = angle;
    q.face_aspect_ratio[f.idx()] = std::isfinite(ratio) ? ratio : nan;
    if (!std::isfinite(ratio))
      ++q.degenerate_faces;
    else
      q.max_aspect_ratio = std::max(q.max_aspect_ratio, ratio);
    q.min_angle = std::min(q.min_angle, angle);
    sum += angle;
    ++triangles;
    ++q.min_angle_histogram[std::min<size_t>(9, size_t(angle / 6))];
  }
  q.mean_min_angle = triangles ? sum / double(triangles) : 0;
  if (!triangles) q.min_angle = 0;
  size_t interior = 0, six = 0;
  for (VertexId v : mesh.vertices()) {
    if (mesh.is_isolated(v)) continue;
    const size_t k = mesh.valence(v);
    ++q.valence_histogram[std::min<size_t>(12, k)];
    if (!mesh.is_boundary(v)) {
      ++interior;
      six += k == 6;
    }
  }
  q.interior_valence6 = interior ? double(six) / double(interior) : 0;
  return q;
}

}  // namespace polylab
