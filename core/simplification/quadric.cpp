#include "core/simplification/quadric.h"

#include <cmath>

#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/parallel/parallel_for.h"

namespace polylab::qem {

bool moved_face_ok(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& x,
                   double max_aspect_ratio) {
  // In squares, without roots: |after| > 1e-12 |p1 - x|^2, and cos(turn) >= 1/2.
  const Vec3 before = (p1 - p0).cross(p2 - p0), after = (p1 - x).cross(p2 - x);
  const double la2 = after.squaredNorm(), lb2 = before.squaredNorm(), d2 = (p1 - x).squaredNorm();
  if (!(la2 > 1e-24 * d2 * d2)) return false;  // degenerate
  const double dot = before.dot(after);
  if (lb2 > 0 && (dot < 0 || 4 * dot * dot < la2 * lb2)) return false;  // flips or turns > 60°
  return !(max_aspect_ratio > 0 && triangle_aspect_ratio(x, p1, p2) > max_aspect_ratio);
}

std::vector<uint32_t> triangle_corners(const HalfedgeMesh& m) {
  std::vector<uint32_t> corners(3 * m.n_faces());
  size_t c = 0;  // written in place: a push per corner costs as much as the walk
  for (FaceId f : m.faces()) {
    const HalfedgeId h = m.halfedge(f), n = m.next(h);
    if (m.next(m.next(n)) != h)
      throw InputError("quadric simplification needs triangles; run mesh.triangulate first");
    corners[c++] = m.from_vertex(h).idx();
    corners[c++] = m.to_vertex(h).idx();
    corners[c++] = m.to_vertex(n).idx();
  }
  return corners;
}

InitialQuadrics initial_quadrics(const HalfedgeMesh& m, const std::vector<uint32_t>& corners,
                                 const QemParams& p) {
  InitialQuadrics q;
  q.quadric.resize(m.vertices_size());
  q.constrained.assign(m.vertices_size(), 0);
  const std::vector<Vec3>& pos = m.positions();
  // In chunks of triangles (serial_chunks): a cold run in WebAssembly leaves baseline code.
  serial_chunks(corners.size() / 3, kSerialChunk, [&](size_t begin, size_t end) {
    for (size_t t = 3 * begin; t < 3 * end; t += 3) {
      const Vec3 &p0 = pos[corners[t]], &p1 = pos[corners[t + 1]], &p2 = pos[corners[t + 2]];
      const Vec3 cross = (p1 - p0).cross(p2 - p0);
      const double area = 0.5 * cross.norm();
      if (!(area > 0)) continue;
      const Vec3 n = cross.normalized();
      // Unweighted planes, as Garland and Heckbert: area weights let small protruding features
      // (ear tips, noses) collapse early, which raised the Hausdorff error in our tests.
      const Quadric plane = Quadric::plane(n, -n.dot(p0), 1.0);
      for (int k = 0; k < 3; ++k) q.quadric[corners[t + k]] += plane;
    }
  });
  const double cos_feature = std::cos(p.feature_angle * M_PI / 180);
  for (EdgeId e : m.edges()) {
    const bool boundary = m.is_boundary(e);
    bool feature = false;
    if (!boundary && p.feature_angle > 0)
      feature = face_normal(m, m.face(e, 0)).dot(face_normal(m, m.face(e, 1))) < cos_feature;
    if (!(boundary ? p.preserve_boundary : feature)) continue;
    // A plane through the edge, perpendicular to each adjacent face, heavily weighted.
    for (int side = 0; side < 2; ++side) {
      const HalfedgeId h = m.halfedge(e, side);
      if (m.is_boundary(h)) continue;
      const Vec3 &p0 = m.position(m.from_vertex(h)), &p1 = m.position(m.to_vertex(h));
      const Vec3 fn = face_normal(m, m.face(h));
      Vec3 n = (p1 - p0).cross(fn);
      if (!(n.norm() > 0)) continue;
      n.normalize();
      const double weight = 100;
      const Quadric plane = Quadric::plane(n, -n.dot(p0), weight);
      q.quadric[m.from_vertex(h).idx()] += plane;
      q.quadric[m.to_vertex(h).idx()] += plane;
    }
    q.constrained[m.vertex(e, 0).idx()] = q.constrained[m.vertex(e, 1).idx()] = 1;
  }
  return q;
}

VertexBlend::VertexBlend(HalfedgeMesh& mesh) : m_(mesh) {
  normal_ = m_.get_vertex_property<Vec3>("v:normal");
  color_ = m_.get_vertex_property<Eigen::Vector3f>("v:color");
  texcoord_ = m_.get_vertex_property<Vec2>("v:texcoord");
}

double VertexBlend::merge(VertexId v0, VertexId v1, const Vec3& x) {
  const Vec3 p0 = m_.position(v0), p1 = m_.position(v1);
  const Vec3 d = p1 - p0;
  const double t =
      d.squaredNorm() > 0 ? std::clamp((x - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.5;
  if (normal_) {
    const Vec3 n = (1 - t) * normal_[v0] + t * normal_[v1];
    normal_[v1] = n.norm() > 0 ? Vec3(n.normalized()) : normal_[v1];
  }
  if (color_) color_[v1] = float(1 - t) * color_[v0] + float(t) * color_[v1];
  if (texcoord_) texcoord_[v1] = (1 - t) * texcoord_[v0] + t * texcoord_[v1];
  return t;
}

}  // namespace polylab::qem
