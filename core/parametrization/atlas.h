// A parametrization of a whole mesh: cut into discs, flatten each chart with a chosen
// method, lay the charts out side by side in the unit square, and store the UVs.
#pragma once

#include <functional>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// A flattening method: UV per vertex of one disc.
using ChartFlattener = std::function<std::vector<Vec2>(const HalfedgeMesh& disc, Progress&)>;

struct AtlasReport {
  size_t charts = 0;
  size_t seam_edges = 0;    // interior edges the cut runs along
  bool per_corner = false;  // true when seams made the UVs per corner (h:texcoord)
};

/// Cuts `mesh` into discs (cut_to_discs), flattens each with `flatten`, and writes the UVs:
/// v:texcoord when no vertex was split, else per-corner h:texcoord with seams (the other one
/// is removed). A single chart that already lies in [0, 1]^2 (a circle or square boundary) is
/// kept as it is; otherwise every chart is scaled to its surface area, the charts are packed
/// in rows by height, and the whole layout is scaled uniformly into [0, 1]^2.
/// The mesh is changed only once every chart has been flattened.
AtlasReport parametrize_atlas(HalfedgeMesh& mesh, const ChartFlattener& flatten,
                              Progress& progress);

/// The edges along which the corner UVs differ on the two sides (texture seams), as pairs of
/// vertex indices; empty for a mesh with per-vertex UVs or none. O(edges).
std::vector<uint32_t> uv_seam_edges(const HalfedgeMesh& mesh);

}  // namespace polylab
