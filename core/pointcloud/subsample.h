// Subsampling a cloud to a given count: uniformly at random, or as a Poisson-disc set by
// weighted sample elimination (Yuksel 2015), which removes, one at a time, the point that
// crowds its neighbours most, and so keeps an even, blue-noise spread.
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

enum class SubsampleMethod { Random, PoissonDisc };

struct SubsampleParams {
  size_t count = 10000;  // points to keep
  SubsampleMethod method = SubsampleMethod::PoissonDisc;
  uint64_t seed = 1;  // for the random method
  /// The area of the surface the points lie on (Poisson disc's radius follows from it);
  /// 0: estimated from the points' spacing.
  double surface_area = 0;
};

/// For each vertex (indexed by VertexId), 1 if it is kept; exactly min(count, n) are kept.
/// Random: O(n). Poisson disc: O(n log n).
std::vector<char> subsample(const HalfedgeMesh& cloud, const SubsampleParams& params,
                            Progress& progress);

}  // namespace polylab
