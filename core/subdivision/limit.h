// Limit positions and normals of Loop and Catmull-Clark surfaces at the control vertices, from
// the eigen-analysis of the subdivision matrix: the limit point is the left eigenvector of
// eigenvalue 1 applied to the one-ring, and the two tangents the left eigenvectors of the
// subdominant pair (Loop: Loop 1987, Hoppe et al. 1994 for boundaries and creases;
// Catmull-Clark: Halstead, Kass and DeRose 1993, "Efficient, fair interpolation using
// Catmull-Clark surfaces"). Boundary vertices follow the cubic B-spline of the boundary curve.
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
