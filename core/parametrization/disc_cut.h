// Cutting a surface into topological discs so that it can be flattened: the cut graph of
// tree-cotree decomposition (Eppstein 2003) with the greedy shortest system of loops
// (Erickson and Whittlesey 2005), plus shortest paths joining every boundary loop to it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

/// The surface cut into discs, one chart per connected component. A corner is a halfedge
/// with a face (the corner at its to-vertex); corners around a vertex that the cut does not
/// separate share one chart vertex (a "wedge").
struct DiscCut {
  struct Chart {
    HalfedgeMesh disc;                  // a topological disc: one boundary loop, chi = 1
    std::vector<uint32_t> mesh_vertex;  // for each disc vertex, the mesh vertex it copies
  };
  std::vector<Chart> charts;
  /// For each halfedge of the input (indexed by HalfedgeId; unused for boundary halfedges):
  /// its chart and the chart vertex at its corner.
  std::vector<uint32_t> corner_chart, corner_vertex;
  std::vector<EdgeId> seam_edges;  // interior edges of the input the cut runs along
  size_t wedges = 0;               // chart vertices in all charts
};

/// Cuts every connected component with faces into a disc. Discs are left as they are; a
/// closed genus-0 component is cut along a shortest path between two far-apart vertices;
/// otherwise the cut is the 2g shortest generator loops through one root vertex (on a
/// boundary if there is one) and the shortest paths from every other boundary to that root.
/// Preconditions: a triangle mesh without deleted elements (InputError otherwise).
/// Cost: O(n log n) (Dijkstra and one sort of the edges).
DiscCut cut_to_discs(const HalfedgeMesh& mesh, Progress& progress);

}  // namespace polylab
