// Renumbering a mesh so that neighbours are near each other in memory. Splits append their
// vertices, edges and faces at the end of the arrays and collapses leave holes, so after a few
// passes of local operations a walk around a vertex reads memory all over the mesh.
#pragma once

#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// Removes deleted elements and renumbers the rest: vertices along the Morton curve of their
/// positions (ties by index), edges and faces by the first of their vertices in that order
/// (ties in their old order). The mesh is the same; only its numbering changes. O(n log n).
void order_for_locality(HalfedgeMesh& mesh);

}  // namespace polylab
