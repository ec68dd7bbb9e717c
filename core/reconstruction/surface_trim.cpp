#include "core/reconstruction/surface_trim.h"

#include <algorithm>
#include <cmath>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

TrimReport keep_only(HalfedgeMesh& mesh, const std::vector<char>& keep) {
  TrimReport r;
  for (FaceId f : mesh.faces()) r.removed_faces += !keep[f.idx()];
  if (r.removed_faces == 0) return r;
  BuildResult kept = keep_faces(mesh, keep);
  r.split_vertices = kept.report.non_manifold_vertices;
  mesh = std::move(kept.mesh);
  return r;
}

constexpr size_t kDensityNeighbours = 16;

// 8 / (pi r^2) at q, r the distance to its 8th nearest point (skipping `skip` of them: a point
// does not count itself).
double density_at(const PointKdTree& tree, const Vec3& q, size_t skip) {
  uint32_t index[kDensityNeighbours + 1];
  double d2[kDensityNeighbours + 1];
  const size_t m = tree.knn(q, kDensityNeighbours + skip, index, d2);
  if (m <= skip || !(d2[m - 1] > 0)) return 0;
  return double(m - skip) / (M_PI * d2[m - 1]);
}

}  // namespace

TrimReport crop_to_points(HalfedgeMesh& mesh, const std::vector<Vec3>& points, double reach,
                          Progress& progress) {
  if (points.empty() || mesh.n_faces() == 0) return {};
  const PointKdTree tree(points);
  std::vector<char> keep(mesh.faces_size(), 0);
  size_t done = 0;
  const double reach2 = reach * reach;
  for (FaceId f : mesh.faces()) {
    if ((++done & 0xFFF) == 0) progress.step(double(done) / double(mesh.n_faces()), "cropping");
    double d2;
    tree.nearest(face_centroid(mesh, f), &d2);
    keep[f.idx()] = d2 <= reach2;
  }
  return keep_only(mesh, keep);
}

TrimReport trim_by_density(HalfedgeMesh& mesh, const std::vector<Vec3>& points, double quantile,
                           Progress& progress) {
  if (points.size() <= kDensityNeighbours || mesh.n_faces() == 0 || !(quantile > 0)) return {};
  const PointKdTree tree(points);
  std::vector<double> own(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if ((i & 0xFFF) == 0) progress.step(0.5 * double(i) / double(points.size()), "trimming");
    own[i] = density_at(tree, points[i], 1);
  }
  const size_t at = std::min(own.size() - 1, size_t(quantile * double(own.size())));
  std::nth_element(own.begin(), own.begin() + long(at), own.end());
  const double threshold = own[at];
  std::vector<double> density(mesh.vertices_size(), 0.0);
  size_t done = 0;
  for (VertexId v : mesh.vertices()) {
    if ((++done & 0xFFF) == 0)
      progress.step(0.5 + 0.5 * double(done) / double(mesh.n_vertices()), "trimming");
    density[v.idx()] = density_at(tree, mesh.position(v), 0);
  }
  // Averaged over a few rings, so that a sparse patch inside the data (a grazing angle) does
  // not become a hole while the empty far side still goes.
  for (int round = 0; round < 3; ++round) {
    std::vector<double> next = density;
    for (VertexId v : mesh.vertices()) {
      double sum = density[v.idx()];
      int count = 1;
      for (VertexId u : mesh.vertices(v)) sum += density[u.idx()], ++count;
      next[v.idx()] = sum / count;
    }
    density.swap(next);
  }
  std::vector<char> keep(mesh.faces_size(), 0);
  for (FaceId f : mesh.faces()) {
    double sum = 0;
    int corners = 0;
    for (HalfedgeId h : mesh.halfedges(f)) sum += density[mesh.to_vertex(h).idx()], ++corners;
    keep[f.idx()] = sum / corners >= threshold;
  }
  return keep_only(mesh, keep);
}

}  // namespace polylab
