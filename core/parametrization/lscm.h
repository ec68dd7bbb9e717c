// Least-squares conformal maps (Levy, Petitjean, Ray and Maillot 2002), in the form of
// Desbrun, Meyer and Alliez 2002 and Mullen et al. 2008: the conformal energy
// E_C = E_Dirichlet(u) + E_Dirichlet(v) - Area(u, v) is a quadratic form whose minimum with two
// pinned vertices is the unique most conformal flattening with a free boundary.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// UV per vertex of a disc (one boundary loop, triangles, none degenerate: InputError
/// otherwise). The two pinned vertices are boundary vertices far apart (the farthest from a
/// boundary vertex, and the farthest from that one), placed at their 3D distance, so the map
/// is at the scale of the surface. One sparse Cholesky solve of 2n unknowns; a developable
/// surface comes out isometric up to round-off.
std::vector<Vec2> flatten_lscm(const HalfedgeMesh& disc, Progress& progress);

}  // namespace polylab
