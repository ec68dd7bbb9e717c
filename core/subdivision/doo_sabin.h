// Doo-Sabin subdivision (Doo and Sabin 1978, "Behaviour of recursive division surfaces near
// extraordinary points"): the dual scheme of the biquadratic B-spline. Every corner of every
// face gets a new point, an affine combination of its face's vertices; the new mesh has a face
// per old face, a quad per old edge and a polygon per old vertex. A boundary refines as the
// quadratic B-spline (Chaikin) of the boundary polygon; a fixed boundary keeps the polygon.
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Subdivides any polygon mesh `params.levels` times. InputError for a crease angle (the
/// scheme has no crease rules here). O(corners) a level.
HalfedgeMesh subdivide_doo_sabin(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress);

}  // namespace polylab
