#include "core/spatial/surface_walk.h"

#include <stdexcept>

#include "core/error.h"

namespace polylab {

SurfaceWalk::SurfaceWalk(const HalfedgeMesh& mesh) {
  if (!mesh.is_triangle_mesh()) throw InputError("a surface walk needs a triangle mesh");
  if (mesh.n_faces() != mesh.faces_size())
    throw std::logic_error("a surface walk numbers triangles as faces: collect the garbage first");
  corners_.resize(mesh.n_faces());
  points_.resize(mesh.n_faces());
  across_.resize(mesh.n_faces());
  fan_start_.assign(mesh.vertices_size() + 1, 0);
  for (FaceId f : mesh.faces()) {
    const uint32_t t = f.idx();
    HalfedgeId h = mesh.halfedge(f);
    for (int k = 0; k < 3; ++k, h = mesh.next(h)) {
      // Corner k starts halfedge k, so edge k (ab, bc, ca) is that halfedge.
      const VertexId v = mesh.from_vertex(h);
      corners_[t][k] = v.idx();
      points_[t][k] = mesh.position(v);
      const HalfedgeId o = mesh.opposite(h);
      across_[t][k] = mesh.is_boundary(o) ? UINT32_MAX : mesh.face(o).idx();
      ++fan_start_[v.idx() + 1];
    }
  }
  for (size_t v = 0; v < mesh.vertices_size(); ++v) fan_start_[v + 1] += fan_start_[v];
  fan_.resize(3 * corners_.size());
  std::vector<uint32_t> fill(fan_start_.begin(), fan_start_.end() - 1);
  for (uint32_t t = 0; t < corners_.size(); ++t)  // in triangle order: each fan is sorted
    for (uint32_t v : corners_[t]) fan_[fill[v]++] = t;
}

double SurfaceWalk::distance2(uint32_t triangle, const Vec3& p, Vec3& closest,
                              TriangleFeature& f) const {
  const auto& t = points_[triangle];
  closest = closest_point_on_triangle(p, t[0], t[1], t[2], &f);
  return (closest - p).squaredNorm();
}

// Corners A, B, C are 0, 1, 2 and edges AB, BC, CA follow, as corners_ and across_ index them.
static_assert(int(TriangleFeature::A) == 0 && int(TriangleFeature::C) == 2 &&
              int(TriangleFeature::AB) == 3 && int(TriangleFeature::CA) == 5);

SurfaceWalk::Hit SurfaceWalk::closest_from(const Vec3& p, uint32_t start, int max_steps) const {
  Hit hit;
  if (start >= corners_.size()) return hit;
  TriangleFeature feature;
  hit.triangle = start;
  hit.distance2 = distance2(start, p, hit.point, feature);
  for (int step = 0; step < max_steps; ++step) {
    Hit next = hit;
    TriangleFeature next_feature = feature;
    auto consider = [&](uint32_t t) {
      Vec3 q;
      TriangleFeature f;
      const double d2 = distance2(t, p, q, f);
      // Strictly nearer than the best so far: in a fan, listed by index, ties go to the lower.
      if (d2 < next.distance2)
        next.point = q, next.distance2 = d2, next.triangle = t, next_feature = f;
    };
    if (feature == TriangleFeature::Face) {
      hit.converged = true;  // the foot of the perpendicular: no neighbour is nearer
      return hit;
    }
    const int k = int(feature);
    if (k >= int(TriangleFeature::AB)) {
      const uint32_t neighbour = across_[hit.triangle][k - int(TriangleFeature::AB)];
      if (neighbour != UINT32_MAX) consider(neighbour);
    } else {
      const uint32_t v = corners_[hit.triangle][k];
      for (uint32_t i = fan_start_[v]; i < fan_start_[v + 1]; ++i)
        if (fan_[i] != hit.triangle) consider(fan_[i]);
    }
    if (!(next.distance2 < hit.distance2)) {
      hit.converged = true;  // nothing around is strictly nearer: a local minimum
      return hit;
    }
    hit = next;
    feature = next_feature;
  }
  return hit;
}

}  // namespace polylab
