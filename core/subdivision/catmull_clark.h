// Catmull-Clark subdivision (Catmull and Clark 1978, "Recursively generated B-spline surfaces
// on arbitrary topological meshes"): a face of n sides splits into n quads around its face
// point; the limit is the bicubic B-spline on regular patches and C1 at extraordinary vertices.
// Boundaries and creases are sharp edges after DeRose, Kass and Truong 1998, "Subdivision
// surfaces in character animation": they refine as cubic B-spline curves, corners stay.
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Subdivides any polygon mesh `params.levels` times (after one level every face is a quad).
/// Each level is O(corners).
HalfedgeMesh subdivide_catmull_clark(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                     Progress& progress);

}  // namespace polylab
