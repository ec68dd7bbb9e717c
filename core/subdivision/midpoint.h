// Midpoint subdivision: the refinement of Loop (triangles into four) or of Catmull-Clark (any
// polygon into quads around its centroid) with every new vertex at the mean of the old ones it
// sits between: the shape stays exactly as it is, only finer (a base for remeshing, a way to
// compare the smoothing schemes with their topology alone).
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Triangle meshes split 1-to-4; other meshes into quads. Boundary and crease settings change
/// nothing (no vertex moves). Each level is O(corners).
HalfedgeMesh subdivide_midpoint(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                Progress& progress);

}  // namespace polylab
