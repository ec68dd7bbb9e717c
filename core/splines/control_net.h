// A quad mesh read as the control nets of tensor-product splines: the vertices of each sheet of
// quads arranged in rows and columns, found by walking the quads from a corner of the sheet.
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

/// The grids of a mesh made of quads that form rectangular sheets (discs whose boundary has four
/// corners of a single face each), one per sheet, in the order of their first corners. Rows run
/// from the corner along the side that keeps the quads' orientation, so the surface's normals
/// face the way the net's do. InputError, saying what is wrong, for anything else.
std::vector<ControlGrid> control_grids(const HalfedgeMesh& net);

}  // namespace polylab
