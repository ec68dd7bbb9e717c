#include "core/parametrization/distortion.h"

#include <cmath>

#include "core/error.h"
#include "core/parametrization/chart_geometry.h"

namespace polylab {

DistortionReport measure_uv_distortion(const HalfedgeMesh& mesh) {
  const auto htex = mesh.get_halfedge_property<Vec2>("h:texcoord");
  const auto vtex = mesh.get_vertex_property<Vec2>("v:texcoord");
  if (!htex && !vtex) throw InputError("the model has no texture coordinates to measure");
  auto corner_uv = [&](HalfedgeId h) { return htex ? htex[h] : vtex[mesh.to_vertex(h)]; };

  struct Face {
    FaceId f;
    double area3d, det, s1, s2;
  };
  std::vector<Face> faces;
  faces.reserve(mesh.n_faces());
  double total3d = 0, total_uv = 0;
  for (FaceId f : mesh.faces()) {
    if (mesh.valence(f) != 3) throw InputError("distortion needs triangles");
    const HalfedgeId h = mesh.halfedge(f);
    const HalfedgeId h0 = mesh.prev(h), h1 = h, h2 = mesh.next(h);  // corners of v0, v1, v2
    const auto x =
        planar_triangle(mesh.position(mesh.to_vertex(h0)), mesh.position(mesh.to_vertex(h1)),
                        mesh.position(mesh.to_vertex(h2)));
    const Vec2 u0 = corner_uv(h0), u1 = corner_uv(h1), u2 = corner_uv(h2);
    Eigen::Matrix2d X, U;
    X << x[1] - x[0], x[2] - x[0];
    U << u1 - u0, u2 - u0;
    const double area3d = 0.5 * std::abs(X.determinant());
    if (!(area3d > 0)) {  // a degenerate surface triangle maps nowhere meaningful
      faces.push_back({f, 0, 0, 0, 0});
      continue;
    }
    const Eigen::Matrix2d J = U * X.inverse();
    // Singular values of a 2x2 matrix in closed form (Blinn 1996).
    const double e = 0.5 * (J(0, 0) + J(1, 1)), g = 0.5 * (J(0, 0) - J(1, 1));
    const double k = 0.5 * (J(1, 0) + J(0, 1)), m = 0.5 * (J(1, 0) - J(0, 1));
    const double q = std::hypot(e, m), r = std::hypot(g, k);
    faces.push_back({f, area3d, J.determinant(), q + r, std::abs(q - r)});
    total3d += area3d;
    total_uv += 0.5 * std::abs(U.determinant());
  }
  DistortionReport out;
  out.face_angle.assign(mesh.faces_size(), NAN);
  out.face_area.assign(mesh.faces_size(), NAN);
  out.face_stretch.assign(mesh.faces_size(), NAN);
  if (!(total_uv > 0) || !(total3d > 0)) {
    out.degenerate = faces.size();
    return out;
  }
  const double scale = std::sqrt(total3d / total_uv);  // UV normalized to the surface's area
  double weight = 0, angle_sum = 0, area_sum = 0, stretch_sum = 0;
  for (const Face& t : faces) {
    const double s1 = t.s1 * scale, s2 = t.s2 * scale;
    if (!(s2 > 1e-12 * s1) || !(t.area3d > 0)) {
      ++out.degenerate;
      continue;
    }
    if (t.det < 0) ++out.flipped;
    const double angle = s1 / s2 - 1, area = std::abs(std::log(s1 * s2));
    const double stretch = std::sqrt(0.5 * (1 / (s1 * s1) + 1 / (s2 * s2)));
    out.face_angle[t.f.idx()] = angle;
    out.face_area[t.f.idx()] = area;
    out.face_stretch[t.f.idx()] = stretch;
    out.angle_max = std::max(out.angle_max, angle);
    out.area_max = std::max(out.area_max, area);
    weight += t.area3d;
    angle_sum += t.area3d * angle;
    area_sum += t.area3d * area;
    stretch_sum += t.area3d * stretch * stretch;
  }
  if (weight > 0) {
    out.angle_mean = angle_sum / weight;
    out.area_mean = area_sum / weight;
    out.stretch_l2 = std::sqrt(stretch_sum / weight);
  }
  return out;
}

}  // namespace polylab
