// Limit positions and normals of Loop and Catmull-Clark surfaces at the control vertices, from
// the eigen-analysis of the subdivision matrix: the limit point is the left eigenvector of
// eigenvalue 1 applied to the one-ring, and the two tangents the left eigenvectors of the
// subdominant pair (Loop: Loop 1987, with the boundary rules of Hoppe et al. 1994;
// Catmull-Clark: Halstead, Kass and DeRose 1993, "Efficient, fair interpolation using
// Catmull-Clark surfaces"). At boundary vertices the masks are those left eigenvectors computed
// for the ring under the schemes' boundary rules (the along tangent antisymmetric, the across
// one symmetric in the ring's mirror), applied to the ring after one level, from which on the
// rules around the vertex stay the same; corners of one face stay.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class LimitScheme { Loop, CatmullClark };

struct LimitResult {
  std::vector<Vec3> positions;  // by VertexId
  std::vector<Vec3> normals;    // unit, by VertexId
};

/// Limit positions and normals of every vertex. Loop needs triangles and Catmull-Clark quads
/// (InputError otherwise, saying which subdivision to run first). O(corners).
LimitResult limit_surface(const HalfedgeMesh& mesh, LimitScheme scheme);

}  // namespace polylab
