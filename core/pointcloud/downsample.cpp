#include "core/pointcloud/downsample.h"

#include <cmath>
#include <unordered_map>

#include "core/error.h"
#include "core/mesh/measures.h"
#include "core/pointcloud/point_cloud.h"

namespace polylab {

HalfedgeMesh voxel_downsample(const HalfedgeMesh& cloud, const VoxelDownsampleParams& params) {
  const std::vector<Vec3> points = checked_points(cloud, 1, "voxel downsampling");
  if (!(params.voxel_size > 0)) throw InputError("the voxel size must be positive");
  const BoundingBox box = bounding_box(cloud);
  const Vec3 cells = (box.max - box.min) / params.voxel_size;
  if (cells.maxCoeff() >= double(1 << 21))
    throw InputError("the voxel size is too small for this model (over 2 million cells a side)");
  const auto normal = cloud.get_vertex_property<Vec3>("v:normal");
  const auto color = cloud.get_vertex_property<Eigen::Vector3f>("v:color");
  struct Cell {
    Vec3 position = Vec3::Zero(), normal = Vec3::Zero();
    Eigen::Vector3f color = Eigen::Vector3f::Zero();
    uint32_t count = 0;
  };
  std::unordered_map<uint64_t, uint32_t> index;  // cell key -> position in `cells_used`
  std::vector<Cell> used;
  index.reserve(points.size() / 4 + 16);
  for (VertexId v : cloud.vertices()) {
    if (cloud.is_deleted(v)) continue;
    const Vec3 c = ((cloud.position(v) - box.min) / params.voxel_size).array().floor();
    const uint64_t key = (uint64_t(c.x()) << 42) | (uint64_t(c.y()) << 21) | uint64_t(c.z());
    auto [it, fresh] = index.emplace(key, uint32_t(used.size()));
    if (fresh) used.emplace_back();
    Cell& cell = used[it->second];
    cell.position += cloud.position(v);
    if (normal) {
      // Normals of one cell may disagree in sign; align them with the first before summing.
      const Vec3 n = normal[v];
      cell.normal += cell.count > 0 && cell.normal.dot(n) < 0 ? -n : n;
    }
    if (color) cell.color += color[v];
    ++cell.count;
  }
  HalfedgeMesh out;
  out.reserve(used.size(), 0, 0);
  auto out_normal = normal ? out.add_vertex_property<Vec3>("v:normal") : VertexProperty<Vec3>();
  auto out_color = color ? out.add_vertex_property<Eigen::Vector3f>("v:color")
                         : VertexProperty<Eigen::Vector3f>();
  for (const Cell& cell : used) {
    const VertexId v = out.new_vertex(cell.position / double(cell.count));
    if (out_normal)
      out_normal[v] = cell.normal.norm() > 0 ? cell.normal.normalized() : Vec3::UnitZ();
    if (out_color) out_color[v] = cell.color / float(cell.count);
  }
  return out;
}

}  // namespace polylab
