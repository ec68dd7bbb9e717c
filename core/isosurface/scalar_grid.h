// A scalar field sampled at the nodes of a regular grid: the input of isosurface extraction.
// NaN marks nodes where the field is unknown (outside a narrow band); cells touching one are
// skipped.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/geometry/bbox.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct ScalarGrid {
  Vec3 origin = Vec3::Zero();  // position of node (0, 0, 0)
  double cell = 1;             // spacing of the nodes
  int nx = 0, ny = 0, nz = 0;  // nodes along each axis
  std::vector<float> values;   // nx * ny * nz, x fastest

  size_t index(int i, int j, int k) const {
    return (size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i);
  }
  Vec3 node(int i, int j, int k) const { return origin + cell * Vec3(i, j, k); }
  size_t size() const { return size_t(nx) * size_t(ny) * size_t(nz); }
};

/// The eight corner values of cell (i, j, k) (corner c at offset (c & 1, c >> 1 & 1, c >> 2 & 1))
/// and the bits of the corners below `iso`; false if a corner is unknown (NaN).
inline bool cell_corners(const ScalarGrid& g, int i, int j, int k, float iso, float v[8],
                         int& inside) {
  inside = 0;
  bool known = true;
  for (int c = 0; c < 8; ++c) {
    v[c] = g.values[g.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))];
    known = known && !std::isnan(v[c]);
    inside |= int(v[c] < iso) << c;
  }
  return known;
}

/// A grid over `box` with `resolution` cells along its longest side and `margin` extra cells on
/// every side, values NaN. InputError for an empty box or a resolution outside [2, 1024].
ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin = 2);
/// The same cells (`resolution` along box's longest side), the grid grown to cover `cover` too.
ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin, const BoundingBox& cover);

/// Fills every node with field(position). Progress per slice.
void sample_field(ScalarGrid& grid, const std::function<double(const Vec3&)>& field,
                  Progress& progress);

}  // namespace polylab
