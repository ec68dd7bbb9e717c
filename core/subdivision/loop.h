// Loop subdivision (Loop 1987, "Smooth subdivision surfaces based on triangles"): every
// triangle splits into four; the limit is the quartic box spline on regular patches (C2) and C1
// at extraordinary vertices. Boundaries and creases follow Hoppe et al. 1994, "Piecewise smooth
// surface reconstruction": they refine as cubic B-spline curves, corners stay, and the edges
// next to a non-regular crease vertex take the 5/8-3/8 mask.
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Loop's weight of the one-ring for a smooth vertex of valence n: the new vertex is
/// (1 - n beta) v + beta * (sum of the ring).
double loop_beta(size_t n);

/// Subdivides a triangle mesh `params.levels` times. InputError for faces that are not
/// triangles. Each level is O(faces).
HalfedgeMesh subdivide_loop(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                            Progress& progress);

}  // namespace polylab
