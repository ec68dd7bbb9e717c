// Kobbelt's sqrt(3) subdivision (Kobbelt 2000, "sqrt(3)-subdivision"): each triangle gets a
// vertex at its centroid, the old vertices relax towards their rings, and every old edge is
// flipped, so a level triples the faces and two levels make a 1-to-9 split. Boundaries and
// creases refine every second level: their edges are not flipped, and on the odd levels they
// are trisected by the cubic B-spline's ternary masks (4 19 4 / 27 for the old vertices, 1 16
// 10 / 27 for the new).
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Subdivides a triangle mesh `params.levels` times (boundaries and creases refine on levels
/// 2, 4, ...). InputError for faces that are not triangles. O(faces) a level.
HalfedgeMesh subdivide_sqrt3(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                             Progress& progress);

}  // namespace polylab
