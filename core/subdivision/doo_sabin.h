// Doo-Sabin subdivision (Doo and Sabin 1978, "Behaviour of recursive division surfaces near
// extraordinary points"): the dual scheme of the biquadratic B-spline. Every corner of every
// face gets a new point, an affine combination of its face's vertices; the new mesh has a face
// per old face, a quad per old edge and a polygon per old vertex. Sharp edges (the boundary and
// creases) cut the surface: each side refines up to the quadratic B-spline (Chaikin 1974) of the
// sharp polygon, which both sides share, so creases stay sharp as in the crease rules of Hoppe
// et al. 1994 for the primal schemes; corners stay where they are. A fixed boundary keeps its
// vertices and halves its edges.
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Subdivides any polygon mesh `params.levels` times; with a selection, only the selected faces,
/// up to a rim that stays where it is (its edges halved, the faces outside taking the midpoints
/// as corners). O(corners) a level.
HalfedgeMesh subdivide_doo_sabin(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress);

}  // namespace polylab
