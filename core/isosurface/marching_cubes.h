// Marching cubes (Lorensen and Cline 1987) on a regular grid, with the ambiguity of every cube
// face resolved by the asymptotic decider (Nielson and Hamann 1991; the tables are in
// cube_contours.h). The two cubes sharing a face always agree: the surface has no cracks, and
// is a closed 2-manifold wherever the zero set is closed and the grid known.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/isosurface/scalar_grid.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct MarchingCubesParams {
  double iso = 0;  // the level extracted; inside is below it, and triangles face outward
  /// Told after every slab of cells (k from 0) of the cells it crossed, (i, j, case) each, the
  /// case being the bits of the corners inside, and of the triangles made so far (a trace).
  std::function<void(int k, const std::vector<std::array<int, 3>>& cells, size_t triangles)>
      on_slab;
};

/// The welded, consistently oriented isosurface (normals toward increasing values). Cells with
/// an unknown (NaN) corner are skipped. Bands of slabs run on all threads (core/parallel) and
/// are welded in order, so the vertices and faces are those of one pass on any thread count.
/// Memory: two slices of edge indices per band besides the output. Cost: O(cells) plus
/// O(output).
HalfedgeMesh marching_cubes(const ScalarGrid& grid, const MarchingCubesParams& params,
                            Progress& progress);

}  // namespace polylab
