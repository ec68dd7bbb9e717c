// A quad mesh read as the control net of a tensor-product spline: its vertices arranged in
// rows and columns, found by walking the quads from a corner of the grid.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

struct ControlGrid {
  size_t rows = 0, columns = 0;
  /// The vertex at row i, column j is vertices[i * columns + j].
  std::vector<VertexId> vertices;
};

/// The grid of a mesh made of quads that form one rectangular sheet (a disc whose boundary has
/// four corners of a single face each). Rows run from the corner along the side that keeps the
/// quads' orientation, so the surface's normals face the way the net's do. InputError, saying
/// what is wrong, for anything else.
ControlGrid control_grid(const HalfedgeMesh& net);

}  // namespace polylab
