#include "core/pointcloud/point_cloud.h"

#include <cmath>

#include "core/error.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

std::vector<Vec3> checked_points(const HalfedgeMesh& cloud, size_t min_points, const char* what) {
  std::vector<Vec3> points;
  points.reserve(cloud.n_vertices());
  for (VertexId v : cloud.vertices()) {
    if (cloud.is_deleted(v)) continue;
    const Vec3& p = cloud.position(v);
    if (!p.allFinite())
      throw InputError(std::string(what) + ": point " + std::to_string(v.idx()) +
                       " has a coordinate that is not finite");
    points.push_back(p);
  }
  if (points.size() < min_points)
    throw InputError(std::string(what) + " needs at least " + std::to_string(min_points) +
                     " points; this model has " + std::to_string(points.size()));
  return points;
}

HalfedgeMesh keep_points(const HalfedgeMesh& cloud, const std::vector<char>& keep) {
  HalfedgeMesh out = cloud;
  for (VertexId v : out.vertices())
    if (!out.is_deleted(v) && !keep[v.idx()]) out.delete_vertex(v);
  out.garbage_collection();
  return out;
}

double mean_point_spacing(const std::vector<Vec3>& points) {
  return points.size() < 2 ? 0.0 : mean_point_spacing(PointKdTree(points));
}

double mean_point_spacing(const PointKdTree& tree) {
  const std::vector<Vec3>& points = tree.points();
  if (points.size() < 2) return 0;
  const size_t step = std::max<size_t>(1, points.size() / 2000);
  double sum = 0;
  size_t n = 0;
  uint32_t index[2];
  double d[2];
  for (size_t i = 0; i < points.size(); i += step) {
    if (tree.knn(points[i], 2, index, d) < 2) continue;
    sum += std::sqrt(d[1]);
    ++n;
  }
  return n ? sum / double(n) : 0;
}

}  // namespace polylab
