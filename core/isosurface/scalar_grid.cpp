#include "core/isosurface/scalar_grid.h"

#include <cmath>
#include <string>

namespace polylab {

ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin) {
  return grid_over(box, resolution, margin, box);
}

ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin, const BoundingBox& cover) {
  if (box.is_empty()) throw InputError("the grid needs a non-empty bounding box");
  if (resolution < 2 || resolution > 1024)
    throw InputError("the grid resolution must be between 2 and 1024 cells, not " +
                     std::to_string(resolution));
  const Vec3 size = box.max - box.min;
  const double longest = size.maxCoeff();
  if (!(longest > 0)) throw InputError("the model is a single point; there is no surface to grid");
  ScalarGrid g;
  g.cell = longest / resolution;
  BoundingBox all = box;
  if (!cover.is_empty()) all.add(cover);
  const Vec3 extent = all.max - all.min;
  g.origin = all.min - margin * g.cell * Vec3::Ones();
  g.nx = int(std::ceil(extent.x() / g.cell)) + 1 + 2 * margin;
  g.ny = int(std::ceil(extent.y() / g.cell)) + 1 + 2 * margin;
  g.nz = int(std::ceil(extent.z() / g.cell)) + 1 + 2 * margin;
  if (double(g.nx) * g.ny * g.nz > 1.2e9)
    throw InputError("the grid would have more than a billion nodes; lower the resolution");
  g.values.assign(g.size(), NAN);
  return g;
}

void sample_field(ScalarGrid& grid, const std::function<double(const Vec3&)>& field,
                  Progress& progress) {
  for_each_node(grid, progress, "sampling the field", [&](int i, int j, int k, size_t n) {
    grid.values[n] = float(field(grid.node(i, j, k)));
  });
}

}  // namespace polylab
