// The modified butterfly scheme (Zorin, Schröder and Sweldens 1996, "Interpolating subdivision
// for meshes with arbitrary topology"; Dyn, Levin and Gregory 1990 for the regular stencil):
// every triangle splits into four, old vertices stay exactly where they are, and each edge
// point comes from the 8-point butterfly stencil between regular vertices, or from the
// extraordinary vertex's own stencil. Boundaries and creases refine by the 4-point scheme
// (Dyn, Levin and Gregory 1987); a stencil vertex missing beyond a boundary is replaced by its
// mirror image across the boundary edge.
#pragma once

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/subdivision/refinement.h"

namespace polylab {

/// Subdivides a triangle mesh `params.levels` times, interpolating: every vertex of a level is
/// a vertex of the next, unmoved. InputError for faces that are not triangles. O(faces) a level.
HalfedgeMesh subdivide_butterfly(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress);

}  // namespace polylab
