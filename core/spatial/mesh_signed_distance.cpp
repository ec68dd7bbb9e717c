#include "core/spatial/mesh_signed_distance.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/mesh/measures.h"

namespace polylab {

MeshSignedDistance::MeshSignedDistance(const HalfedgeMesh& mesh)
    : bvh_(mesh), vertex_normals_(vertex_normals(mesh, NormalWeighting::Angle)) {
  if (!mesh.is_triangle_mesh())
    throw InputError("a signed distance to a mesh needs triangles; triangulate it first");
  // The BVH indexes faces in order, one triangle each, corners in face order.
  std::vector<Vec3> normal_of_face(mesh.faces_size(), Vec3::Zero());
  for (FaceId f : mesh.faces()) {
    const Vec3 n = face_normal(mesh, f);
    normal_of_face[f.idx()] = n.allFinite() ? n : Vec3::Zero();
  }
  corners_.resize(bvh_.size());
  edge_normals_.resize(bvh_.size());
  face_normals_.resize(bvh_.size());
  for (uint32_t t = 0; t < bvh_.size(); ++t) {
    const FaceId f = bvh_.face(t);
    face_normals_[t] = normal_of_face[f.idx()];
    int k = 0;
    HalfedgeId hs[3];
    for (HalfedgeId h : mesh.halfedges(f)) hs[k++] = h;
    // halfedges(f) starts at halfedge(f), whose from-vertex is the BVH triangle's first corner.
    for (int i = 0; i < 3; ++i) {
      corners_[t][size_t(i)] = uint32_t(mesh.from_vertex(hs[i]).idx());
      const HalfedgeId other = mesh.opposite(hs[i]);
      const FaceId g = mesh.face(other);
      edge_normals_[t][size_t(i)] =
          normal_of_face[f.idx()] + (g.is_valid() ? normal_of_face[g.idx()] : Vec3::Zero());
    }
  }
}

double MeshSignedDistance::operator()(const Vec3& p, double max_distance) const {
  const TriangleBvh::Hit hit = bvh_.closest_within(p, max_distance);
  if (hit.triangle == UINT32_MAX) return std::numeric_limits<double>::quiet_NaN();
  const uint32_t t = hit.triangle;
  Vec3 n = face_normals_[t];
  switch (hit.feature) {
    case TriangleFeature::A:
      n = vertex_normals_[corners_[t][0]];
      break;
    case TriangleFeature::B:
      n = vertex_normals_[corners_[t][1]];
      break;
    case TriangleFeature::C:
      n = vertex_normals_[corners_[t][2]];
      break;
    case TriangleFeature::AB:
      n = edge_normals_[t][0];
      break;
    case TriangleFeature::BC:
      n = edge_normals_[t][1];
      break;
    case TriangleFeature::CA:
      n = edge_normals_[t][2];
      break;
    case TriangleFeature::Face:
      n = face_normals_[t];
      break;
  }
  return (p - hit.point).dot(n) < 0 ? -hit.distance : hit.distance;
}

}  // namespace polylab
