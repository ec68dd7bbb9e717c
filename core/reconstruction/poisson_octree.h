// The adaptive octree of screened Poisson reconstruction (Kazhdan, Bolitho and Hoppe 2006;
// Kazhdan and Hoppe 2013), kept as one layer of nodes per depth over the unit cube. Every node
// carries a degree-2 B-spline centred on it (support: the node and one node on each side), and
// the function is the sum of the splines of every depth: coarse depths hold the shape, fine
// ones the detail near the samples.
//
// The tree is refined around the samples only: a block of siblings is "active" (its nodes
// have unknowns) where a sample reaching its depth is within one node, and the layer keeps
// "ghost" nodes out to three nodes, where coarser functions are still expressed at this depth
// (prolongation) so that every same-depth stencil of an active node finds all its neighbours,
// and every such neighbour its parent's. Nodes come in blocks of eight siblings, and each
// block knows the blocks of its parent's 27 neighbours: neighbour lookups are array reads,
// never hash lookups.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/mesh/halfedge_mesh.h"

namespace polylab {

constexpr uint32_t kNoNode = UINT32_MAX;

/// The degree-2 B-spline of unit width centred at 0 (support [-1.5, 1.5]), its derivative, and
/// the 1D integrals of products of two such splines `delta` apart, delta in [-2, 2].
namespace bspline2 {
inline double value(double t) {
  const double a = t < 0 ? -t : t;
  if (a < 0.5) return 0.75 - a * a;
  if (a < 1.5) return 0.5 * (1.5 - a) * (1.5 - a);
  return 0;
}
inline double derivative(double t) {
  const double a = t < 0 ? -t : t;
  const double s = t < 0 ? -1.0 : 1.0;
  if (a < 0.5) return -2 * t;
  if (a < 1.5) return -s * (1.5 - a);
  return 0;
}
/// The three splines that are non-zero at a point of a node: the weights of the splines of
/// the nodes at offsets -1, 0, +1, for the point at fraction t in [0, 1) across its node.
inline void weights(double t, double out[3]) {
  out[0] = 0.5 * (1 - t) * (1 - t);
  out[1] = 0.75 - (t - 0.5) * (t - 0.5);
  out[2] = 0.5 * t * t;
}
inline void derivative_weights(double t, double out[3]) {
  out[0] = -(1 - t);
  out[1] = -2 * (t - 0.5);
  out[2] = t;
}
struct Integrals {
  double mass[5];       // int B(t) B(t + delta) dt
  double stiffness[5];  // int B'(t) B'(t + delta) dt
  double mixed[5];      // int B'(t) B(t + delta) dt
};
/// Computed once by Gauss quadrature (exact: the products are piecewise quartic).
const Integrals& integrals();
}  // namespace bspline2

struct OctreeLayer {
  int depth = 0;
  /// Per block of eight siblings: the parent node one layer up.
  std::vector<uint32_t> parent;
  /// Per block: the blocks of the parent's 27 neighbours (offsets -1..1, x fastest), kNoNode
  /// where that neighbour has no children.
  std::vector<std::array<uint32_t, 27>> neighbour_blocks;
  /// Per node: its block of children one layer down, or kNoNode for a leaf.
  std::vector<uint32_t> children;
  /// Per node: 1 if it carries an unknown (a node of the system), 0 for a ghost. Active blocks
  /// come first: nodes 0 .. 8 * active_blocks - 1 are the active ones.
  std::vector<uint8_t> active;
  size_t active_blocks = 0;
  /// Per node: integer coordinates at this depth, packed 10 bits each (x | y << 10 | z << 20).
  std::vector<uint32_t> key;

  size_t size() const { return children.size(); }
  size_t blocks() const { return parent.size(); }
  size_t active_size() const { return 8 * active_blocks; }
  int coordinate(uint32_t node, int axis) const { return int((key[node] >> (10 * axis)) & 1023); }
  /// The 27 nodes at offsets -1..1 from node n (x fastest), kNoNode where absent.
  void neighbours27(uint32_t n, uint32_t out[27]) const;
  /// The node at offset (dx, dy, dz), each in [-2, 2], from node n, or kNoNode.
  uint32_t neighbour(uint32_t n, int dx, int dy, int dz) const {
    const uint32_t c = n & 7;
    const int tx = int(c & 1) + dx, ty = int((c >> 1) & 1) + dy, tz = int((c >> 2) & 1) + dz;
    // Block offset -1, 0 or 1 along each axis, and the child bit within that block.
    const int bx = (tx + 2) / 2 - 1, by = (ty + 2) / 2 - 1, bz = (tz + 2) / 2 - 1;
    const uint32_t b = neighbour_blocks[n >> 3][size_t((bz + 1) * 9 + (by + 1) * 3 + (bx + 1))];
    if (b == kNoNode) return kNoNode;
    return 8 * b + uint32_t(((tz + 2) & 1) << 2 | ((ty + 2) & 1) << 1 | ((tx + 2) & 1));
  }
};

struct PoissonOctree {
  int max_depth = 0;
  /// layers[d] for d = 1..max_depth; layers[0] is empty (the root is implied: depth 1 is one
  /// block, complete).
  std::vector<OctreeLayer> layers;
};

struct OctreeSample {
  Vec3 position;  // in the unit cube
  int max_depth;  // the finest depth it is splatted at
};

/// Builds the octree: complete down to `full_depth`, then refined where samples reach, with
/// active blocks within one node of a sample's node and ghosts out to three. Also returns,
/// per depth, the node holding each sample (kNoNode below a sample's max_depth).
/// Cost: O(n * max_depth + nodes).
PoissonOctree build_poisson_octree(const std::vector<OctreeSample>& samples, int max_depth,
                                   int full_depth, std::vector<std::vector<uint32_t>>* sample_nodes,
                                   Progress& progress);

/// The values of `field` (one per node, or one per active node: the others count as 0) at the
/// 6x6x6 nodes around block b: the block's own at [2..3], its neighbours' around, 0 where a
/// neighbour block is missing. Indexed [z][y][x].
void gather_block(const OctreeLayer& layer, uint32_t b, const std::vector<double>& field,
                  double local[6][6][6]);

/// Upsamples coefficients of depth d-1 to depth d (the two-scale relation of degree-2
/// B-splines, weights 1/4 3/4 3/4 1/4 per axis): fine[q] = sum_j P(q, j) coarse[j] for every
/// node q of `fine_layer`. The same function expressed with the finer splines.
void prolong(const OctreeLayer& coarse_layer, const std::vector<double>& coarse,
             const OctreeLayer& fine_layer, std::vector<double>& fine);
/// The same for several fields at once (one neighbour lookup per block for all of them).
void prolong(const OctreeLayer& coarse_layer, const std::vector<const std::vector<double>*>& coarse,
             const OctreeLayer& fine_layer, const std::vector<std::vector<double>*>& fine);
/// The transpose: coarse[j] += sum_q P(q, j) fine[q] (integrals against coarse splines from
/// integrals against fine ones).
void restrict_to_coarser(const OctreeLayer& fine_layer, const std::vector<double>& fine,
                         const OctreeLayer& coarse_layer, std::vector<double>& coarse);

}  // namespace polylab
