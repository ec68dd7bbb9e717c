// Fixed-boundary flattening of a disc (Floater and Hormann 2005, "Surface parameterization:
// a tutorial and survey"): the boundary goes to a convex polygon by arc length and every
// interior vertex to the weighted average of its neighbours, one sparse linear solve.
#pragma once

#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class FlatteningWeights {
  Uniform,    // Tutte (1963): 1 per edge; a valid embedding for any convex boundary
  MeanValue,  // Floater (2003): tan(a/2 + b/2) / |e|, positive, shape preserving
  Cotangent,  // harmonic map (Eck et al. 1995, Pinkall and Polthier 1993); may fold
};

enum class BoundaryShape { Circle, Square };

struct FixedBoundaryParams {
  FlatteningWeights weights = FlatteningWeights::MeanValue;
  /// The circle is centred at (0.5, 0.5) with radius 0.5; the square is [0, 1]^2 with its
  /// corners at the boundary vertices nearest to quarters of the boundary's length.
  BoundaryShape boundary = BoundaryShape::Circle;
};

/// UV per vertex of a disc (one boundary loop, triangles, none degenerate: InputError
/// otherwise). With uniform or mean-value weights and the circle, Tutte's theorem and
/// Floater's extension of it guarantee no flipped triangle. Symmetric weights use a sparse
/// Cholesky factorization, mean-value weights a sparse LU; cost about O(n^1.5) for a
/// planar-like mesh.
std::vector<Vec2> flatten_fixed_boundary(const HalfedgeMesh& disc,
                                         const FixedBoundaryParams& params, Progress& progress);

}  // namespace polylab
