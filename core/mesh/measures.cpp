#include "core/mesh/measures.h"

#include <cmath>

namespace polylab {

namespace {
// Twice the vector area of the polygon. Positions are taken relative to the first corner so
// faces far from the origin keep their precision.
Vec3 newell_vector(const HalfedgeMesh& mesh, FaceId f) {
  Vec3 n = Vec3::Zero();
  const Vec3 origin = mesh.position(mesh.to_vertex(mesh.halfedge(f)));
  for (HalfedgeId h : mesh.halfedges(f))
    n += (mesh.position(mesh.from_vertex(h)) - origin)
             .cross(mesh.position(mesh.to_vertex(h)) - origin);
  return n;
}
}  // namespace

Vec3 face_normal(const HalfedgeMesh& mesh, FaceId f) {
  Vec3 n = newell_vector(mesh, f);
  double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double face_area(const HalfedgeMesh& mesh, FaceId f) {
  return 0.5 * newell_vector(mesh, f).norm();
}

Vec3 face_centroid(const HalfedgeMesh& mesh, FaceId f) {
  Vec3 c = Vec3::Zero();
  int n = 0;
  for (VertexId v : mesh.vertices(f)) {
    c += mesh.position(v);
    ++n;
  }
  return n ? Vec3(c / n) : c;
}

std::vector<Vec3> vertex_normals(const HalfedgeMesh& mesh, NormalWeighting weighting) {
  std::vector<Vec3> normals(mesh.vertices_size(), Vec3::Zero());
  // One pass over faces: each corner adds its face's contribution to its vertex.
  for (FaceId f : mesh.faces()) {
    const Vec3 newell = newell_vector(mesh, f);
    const double len = newell.norm();
    if (len == 0) continue;
    const Vec3 unit = newell / len;
    for (HalfedgeId h : mesh.halfedges(f)) {
      const uint32_t v = mesh.to_vertex(h).idx();
      if (weighting == NormalWeighting::Area) {
        normals[v] += 0.5 * newell;
      } else {
        const Vec3& p = mesh.positions()[v];
        const Vec3 a = mesh.position(mesh.from_vertex(h)) - p;
        const Vec3 b = mesh.position(mesh.to_vertex(mesh.next(h))) - p;
        normals[v] += std::atan2(a.cross(b).norm(), a.dot(b)) * unit;
      }
    }
  }
  for (Vec3& n : normals) {
    const double len = n.norm();
    n = len > 0 ? Vec3(n / len) : Vec3::Zero();
  }
  return normals;
}

VertexProperty<Vec3> compute_vertex_normals(HalfedgeMesh& mesh, NormalWeighting weighting) {
  auto property = mesh.vertex_property<Vec3>("v:normal", Vec3::Zero());
  property.vector() = vertex_normals(mesh, weighting);
  return property;
}

FaceProperty<Vec3> compute_face_normals(HalfedgeMesh& mesh) {
  auto normals = mesh.face_property<Vec3>("f:normal", Vec3::Zero());
  for (FaceId f : mesh.faces()) normals[f] = face_normal(mesh, f);
  return normals;
}

double surface_area(const HalfedgeMesh& mesh) {
  double area = 0;
  for (FaceId f : mesh.faces()) area += face_area(mesh, f);
  return area;
}

double enclosed_volume(const HalfedgeMesh& mesh) {
  double six_volume = 0;
  for (FaceId f : mesh.faces()) {
    HalfedgeId h0 = mesh.halfedge(f);
    const Vec3& p0 = mesh.position(mesh.from_vertex(h0));
    for (HalfedgeId h = mesh.next(h0); mesh.next(h) != h0; h = mesh.next(h))
      six_volume +=
          p0.dot(mesh.position(mesh.from_vertex(h)).cross(mesh.position(mesh.to_vertex(h))));
  }
  return six_volume / 6.0;
}

BoundingBox bounding_box(const HalfedgeMesh& mesh) {
  BoundingBox box;
  for (VertexId v : mesh.vertices()) box.add(mesh.position(v));
  return box;
}

EdgeLengthStats edge_length_stats(const HalfedgeMesh& mesh) {
  EdgeLengthStats s;
  double sum = 0, sum_sq = 0;
  s.min = INFINITY;
  s.max = 0;
  for (EdgeId e : mesh.edges()) {
    const double l = edge_length(mesh, e);
    s.min = std::min(s.min, l);
    s.max = std::max(s.max, l);
    sum += l;
    sum_sq += l * l;
    ++s.count;
  }
  if (s.count == 0) return EdgeLengthStats{};
  s.mean = sum / double(s.count);
  s.stddev = std::sqrt(std::max(0.0, sum_sq / double(s.count) - s.mean * s.mean));
  return s;
}

}  // namespace polylab
