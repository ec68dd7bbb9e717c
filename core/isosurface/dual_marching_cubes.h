// Dual marching cubes (Schaefer and Warren 2004, "Dual marching cubes: primal contouring of
// dual grids"): isosurfaces of a field known at the centres of an octree's leaves. The dual
// grid joins the centres of the leaves around every vertex of the octree into a cell (a cube
// whose corners may coincide where leaves of different sizes meet); the dual cells tile the
// space between the leaf centres and neighbouring cells share whole faces, so marching cubes
// in each of them (with the same face decisions on both sides of a face) gives a surface
// without cracks across changes of depth. The cells are enumerated by the recursive cell,
// face, edge and vertex procedures of Ju, Losasso, Schaefer and Warren (2002).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/mesh/build.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

constexpr uint32_t kOctreeLeaf = UINT32_MAX;

/// An octree over a cube, depth by depth. Depth 0 holds the root (node 0). Node n at depth d
/// has its children at depth d + 1, nodes first_child[d][n] + c for c in 0..7 (child c at
/// offset (c & 1, (c >> 1) & 1, (c >> 2) & 1)), or first_child[d][n] == kOctreeLeaf. value[d][n]
/// is the field at the centre of leaf n (inside is below 0; NaN where unknown: cells touching
/// an unknown leaf are skipped). Nodes no traversal reaches may sit in the arrays too.
struct LeafOctree {
  Vec3 origin = Vec3::Zero();  // the root cube's lowest corner
  double size = 1;             // and its side
  std::vector<std::vector<uint32_t>> first_child;
  std::vector<std::vector<float>> value;
  /// The field anywhere, when known: each crossing found by linear interpolation between two
  /// leaf centres is then refined by `refinements` steps of regula falsi on it.
  std::function<double(const Vec3&)> field;
  int refinements = 1;
};

struct DualMarchingCubesReport {
  size_t dual_cells = 0;  // cells with a sign change
  BuildReport build;      // non-manifold configurations split apart (collapsed cells)
};

/// The welded isosurface at 0, oriented with normals toward increasing values. Vertices lie on
/// the segments between neighbouring leaf centres, by linear interpolation. Cost: O(nodes).
HalfedgeMesh dual_marching_cubes(const LeafOctree& tree, Progress& progress,
                                 DualMarchingCubesReport* report = nullptr);

}  // namespace polylab
