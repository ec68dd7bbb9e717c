#include "core/isosurface/scalar_grid.h"

#include <cmath>
#include <string>

namespace polylab {

ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin) {
  if (box.is_empty()) throw InputError("the grid needs a non-empty bounding box");
  if (resolution < 2 || resolution > 1024)
    throw InputError("the grid resolution must be between 2 and 1024 cells, not " +
                     std::to_string(resolution));
  const Vec3 size = box.max - box.min;
  const double longest = size.maxCoeff();
  if (!(longest > 0)) throw InputError("the model is a single point; there is no surface to grid");
  ScalarGrid g;
  g.cell = longest / resolution;
  g.origin = box.min - margin * g.cell * Vec3::Ones();
  g.nx = int(std::ceil(size.x() / g.cell)) + 1 + 2 * margin;
  g.ny = int(std::ceil(size.y() / g.cell)) + 1 + 2 * margin;
  g.nz = int(std::ceil(size.z() / g.cell)) + 1 + 2 * margin;
  g.values.assign(g.size(), NAN);
  return g;
}

void sample_field(ScalarGrid& grid, const std::function<double(const Vec3&)>& field,
                  Progress& progress) {
  for (int k = 0; k < grid.nz; ++k) {
    progress.step(double(k) / grid.nz, "sampling the field");
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        grid.values[grid.index(i, j, k)] = float(field(grid.node(i, j, k)));
  }
}

}  // namespace polylab
