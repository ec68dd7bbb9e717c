#include "core/simplification/distance_tracking.h"

#include <algorithm>
#include <cmath>

#include "core/geometry/closest_point.h"

namespace polylab {

DistanceTracker::DistanceTracker(const HalfedgeMesh& original)
    : original_(original), first_point_(original.faces_size(), kNone) {
  auto add = [this](const Vec3& p, FaceId f) {
    next_point_.push_back(first_point_[f.idx()]);
    first_point_[f.idx()] = uint32_t(points_.size());
    points_.push_back(p);
  };
  for (VertexId v : original.vertices())
    for (HalfedgeId g : original.halfedges(v))
      if (original.face(g).is_valid()) {
        add(original.position(v), original.face(g));
        break;
      }
  for (FaceId f : original.faces())
    for (HalfedgeId h : original.halfedges(f))
      if (original.opposite(h).idx() > h.idx() || original.is_boundary(original.opposite(h)))
        add(0.5 * (original.position(original.from_vertex(h)) +
                   original.position(original.to_vertex(h))),
            f);
  for (FaceId f : original.faces()) {
    Vec3 centroid = Vec3::Zero();
    int corners = 0;
    for (VertexId v : original.vertices(f)) centroid += original.position(v), ++corners;
    add(centroid / corners, f);
  }
}

void DistanceTracker::prepare(const HalfedgeMesh& mesh, HalfedgeId h, const Vec3& x) {
  measured_ = false;
  changed_.clear();
  new_of_changed_.clear();
  new_faces_.clear();
  new_triangles_.clear();
  const VertexId v0 = mesh.from_vertex(h), v1 = mesh.to_vertex(h);
  const FaceId fl = mesh.face(h), fr = mesh.face(mesh.opposite(h));
  // The two faces on h go away; they come up around both ends, and are taken at v0. Every
  // other face around v0 or v1 holds only one of them (the link condition, checked before).
  for (VertexId v : {v0, v1})
    for (HalfedgeId g : mesh.halfedges(v)) {
      const FaceId f = mesh.face(g);
      if (!f.is_valid()) continue;
      const bool deleted = f == fl || f == fr;
      if (deleted && v == v1) continue;
      changed_.push_back(f);
      new_of_changed_.push_back(deleted ? kNoFace : new_faces_.size());
      if (deleted) continue;
      // g leaves v, so the face after the collapse is x, then the two corners after v.
      const HalfedgeId after = mesh.next(g);
      new_faces_.push_back(f);
      new_triangles_.push_back(
          {x, mesh.position(mesh.from_vertex(after)), mesh.position(mesh.to_vertex(after))});
    }
}

double DistanceTracker::from_original(double limit) {
  moves_.clear();
  if (new_triangles_.empty()) return INFINITY;
  // A bounding sphere per new face: a point farther from it than from the nearest face so far
  // skips the exact test.
  spheres_.clear();
  for (const auto& t : new_triangles_) {
    const Vec3 c = (t[0] + t[1] + t[2]) / 3;
    spheres_.push_back({c, std::sqrt(std::max({(t[0] - c).squaredNorm(), (t[1] - c).squaredNorm(),
                                               (t[2] - c).squaredNorm()}))});
  }
  auto distance2 = [this](const Vec3& p, size_t i) {
    const auto& t = new_triangles_[i];
    return (closest_point_on_triangle(p, t[0], t[1], t[2]) - p).squaredNorm();
  };
  double worst = 0;
  for (size_t k = 0; k < changed_.size(); ++k) {
    const FaceId f = changed_[k];
    const size_t own = new_of_changed_[k];  // the face's own new shape (kNoFace: deleted)
    for (uint32_t p = first_point_[f.idx()]; p != kNone; p = next_point_[p]) {
      const Vec3& x = points_[p];
      // A point that stays within the largest distance so far from its own face stays there:
      // it cannot raise the maximum, and its face is a fine home.
      double best = own != kNoFace ? distance2(x, own) : INFINITY;
      size_t nearest = own;
      if (!(best <= worst * worst))
        for (size_t i = 0; i < new_triangles_.size(); ++i) {
          if (i == own) continue;
          const double gap = (x - spheres_[i].first).norm() - spheres_[i].second;
          if (gap > 0 && gap * gap >= best) continue;
          const double d2 = distance2(x, i);
          if (d2 < best) best = d2, nearest = i;
        }
      worst = std::max(worst, std::sqrt(best));
      if (worst > limit) return worst;
      moves_.push_back({p, new_faces_[nearest]});
    }
  }
  measured_ = true;
  return worst;
}

double DistanceTracker::to_original(double at_least, double limit) const {
  double worst = at_least;
  uint32_t hint = UINT32_MAX;
  // A barycentric grid of step 1/4 on each new face (x, a, b): x itself (the quadric's
  // optimum may lie off the surface, at a tip) and the 12 points on the edges and inside,
  // but not the corners a and b (measured when they were placed). Sparser grids, or leaving x out,
  // let the distance measured afterwards exceed the tracked one by a third.
  constexpr int kSteps = 4;
  for (const auto& t : new_triangles_)
    for (int i = 0; i <= kSteps; ++i)
      for (int j = 0; i + j <= kSteps; ++j) {
        const int k = kSteps - i - j;
        if (j == kSteps || k == kSteps) continue;
        const Vec3 y = (i * t[0] + j * t[1] + k * t[2]) / double(kSteps);
        // Most samples are nearer than the largest distance so far: a search that stops at
        // the first triangle within it settles them.
        if (original_.any_within(y, worst, hint)) continue;
        const TriangleBvh::Hit hit = original_.closest(y);
        worst = hit.distance;
        hint = hit.triangle;
        if (worst > limit) return worst;
      }
  return worst;
}

void DistanceTracker::commit() {
  if (!measured_) return;
  for (FaceId f : changed_) first_point_[f.idx()] = kNone;
  for (const auto& [p, f] : moves_) {
    next_point_[p] = first_point_[f.idx()];
    first_point_[f.idx()] = p;
  }
  measured_ = false;
}

}  // namespace polylab
