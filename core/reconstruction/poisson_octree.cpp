#include "core/reconstruction/poisson_octree.h"

#include <algorithm>
#include <cmath>

namespace polylab {

namespace bspline2 {

const Integrals& integrals() {
  static const Integrals table = [] {
    // Both factors are polynomial between half-integers: 3-point Gauss-Legendre on each unit
    // interval of the first spline's support is exact (degree 4 at most).
    const double node[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
    const double weight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    Integrals t{};
    for (int d = -2; d <= 2; ++d) {
      double m = 0, s = 0, x = 0;
      for (int k = -1; k <= 1; ++k)
        for (int q = 0; q < 3; ++q) {
          const double u = k + 0.5 * node[q], w = 0.5 * weight[q];
          m += w * value(u) * value(u + d);
          s += w * derivative(u) * derivative(u + d);
          x += w * derivative(u) * value(u + d);
        }
      t.mass[d + 2] = m;
      t.stiffness[d + 2] = s;
      t.mixed[d + 2] = x;
    }
    return t;
  }();
  return table;
}

}  // namespace bspline2

namespace {

uint32_t pack(int x, int y, int z) {
  return uint32_t(x) | uint32_t(y) << 10 | uint32_t(z) << 20;
}

// The child bits of a unit-cube position at depth d (its node's coordinates' lowest bits).
uint32_t child_bits(const Vec3& p, int depth) {
  const double scale = double(1 << depth);
  const int limit = (1 << depth) - 1;
  uint32_t bits = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const int c = std::clamp(int(std::floor(p[axis] * scale)), 0, limit);
    bits |= uint32_t(c & 1) << axis;
  }
  return bits;
}

// Adds the block of node n's children to `next`.
void add_children(OctreeLayer& layer, uint32_t n, bool active, OctreeLayer& next) {
  layer.children[n] = uint32_t(next.blocks());
  next.parent.push_back(n);
  const int x = layer.coordinate(n, 0), y = layer.coordinate(n, 1), z = layer.coordinate(n, 2);
  for (uint32_t c = 0; c < 8; ++c) {
    next.children.push_back(kNoNode);
    next.active.push_back(uint8_t(active));
    next.key.push_back(pack(2 * x + int(c & 1), 2 * y + int((c >> 1) & 1), 2 * z + int(c >> 2)));
  }
}

}  // namespace

PoissonOctree build_poisson_octree(const std::vector<OctreeSample>& samples, int max_depth,
                                   int full_depth,
                                   std::vector<std::vector<uint32_t>>* sample_nodes_out,
                                   Progress& progress) {
  if (max_depth < 1 || max_depth > 10)
    throw InputError("the octree depth must be between 1 and 10");
  PoissonOctree tree;
  tree.max_depth = max_depth;
  tree.layers.resize(size_t(max_depth) + 1);
  std::vector<std::vector<uint32_t>> sample_nodes(size_t(max_depth) + 1);
  // Depth 1: the root's eight children, one block whose only neighbour block is itself.
  {
    OctreeLayer& first = tree.layers[1];
    first.depth = 1;
    first.parent.push_back(0);
    first.active_blocks = 1;
    std::array<uint32_t, 27> nb;
    nb.fill(kNoNode);
    nb[13] = 0;
    first.neighbour_blocks.push_back(nb);
    for (uint32_t c = 0; c < 8; ++c) {
      first.children.push_back(kNoNode);
      first.active.push_back(1);
      first.key.push_back(pack(int(c & 1), int((c >> 1) & 1), int(c >> 2)));
    }
    sample_nodes[1].resize(samples.size());
    for (size_t s = 0; s < samples.size(); ++s)
      sample_nodes[1][s] = child_bits(samples[s].position, 1);
  }
  for (int d = 1; d < max_depth; ++d) {
    progress.step(double(d) / max_depth, "octree");
    OctreeLayer& layer = tree.layers[size_t(d)];
    OctreeLayer& next = tree.layers[size_t(d) + 1];
    next.depth = d + 1;
    // Around the node c that a sample going deeper has at depth d + 1, the nodes within one
    // node are active (they carry the sample's splines) and those within three exist, so that
    // each active node finds its neighbours two nodes out, and each of those its parent's
    // neighbours (for upsampling). Per axis, with c's parent p at depth d: active children
    // come from p and the neighbour on c's side, existing ones from p - 2 .. p + 1 (c the
    // lower child) or p - 1 .. p + 2.
    // mark: 2 where the children are active, 1 where they are ghosts.
    std::vector<uint8_t> mark(layer.size(), 0);
    std::vector<std::pair<uint32_t, uint32_t>> seeds;  // (node at depth d, child bits of c)
    if (d < full_depth) {
      std::fill(mark.begin(), mark.end(), uint8_t(2));
    } else {
      for (size_t s = 0; s < samples.size(); ++s)
        if (samples[s].max_depth > d)
          seeds.emplace_back(sample_nodes[size_t(d)][s], child_bits(samples[s].position, d + 1));
      std::sort(seeds.begin(), seeds.end());
      seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
      for (const auto& [n, bits] : seeds) {
        const int lo[3] = {(bits & 1) ? -1 : -2, (bits & 2) ? -1 : -2, (bits & 4) ? -1 : -2};
        for (int dz = lo[2]; dz <= lo[2] + 3; ++dz)
          for (int dy = lo[1]; dy <= lo[1] + 3; ++dy)
            for (int dx = lo[0]; dx <= lo[0] + 3; ++dx) {
              const uint32_t q = layer.neighbour(n, dx, dy, dz);
              if (q == kNoNode) continue;
              // The two innermost of the four along every axis give active children.
              const bool inner = dx >= lo[0] + 1 && dx <= lo[0] + 2 && dy >= lo[1] + 1 &&
                                 dy <= lo[1] + 2 && dz >= lo[2] + 1 && dz <= lo[2] + 2;
              mark[q] = std::max(mark[q], uint8_t(inner ? 2 : 1));
            }
      }
    }
    // Active blocks first, so that the active nodes are one range.
    for (uint32_t n = 0; n < layer.size(); ++n)
      if (mark[n] == 2) add_children(layer, n, true, next);
    next.active_blocks = next.blocks();
    for (uint32_t n = 0; n < layer.size(); ++n)
      if (mark[n] == 1) add_children(layer, n, false, next);
    next.neighbour_blocks.resize(next.blocks());
    for (size_t b = 0; b < next.blocks(); ++b) {
      const uint32_t p = next.parent[b];
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const uint32_t q = layer.neighbour(p, dx, dy, dz);
            next.neighbour_blocks[b][size_t((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1))] =
                q == kNoNode ? kNoNode : layer.children[q];
          }
    }
    std::vector<uint32_t>& here = sample_nodes[size_t(d)];
    std::vector<uint32_t>& below = sample_nodes[size_t(d) + 1];
    below.assign(samples.size(), kNoNode);
    for (size_t s = 0; s < samples.size(); ++s) {
      if (samples[s].max_depth <= d) continue;
      const uint32_t block = layer.children[here[s]];
      below[s] = 8 * block + child_bits(samples[s].position, d + 1);
    }
  }
  if (sample_nodes_out) *sample_nodes_out = std::move(sample_nodes);
  return tree;
}

namespace {

// For child c of a block and offset k (-1..1 per axis, x fastest): which of the block's 27
// neighbour blocks holds that node, and the node's child bits there.
struct NeighbourTable {
  uint8_t block[8][27];
  uint8_t child[8][27];
  NeighbourTable() {
    for (int c = 0; c < 8; ++c)
      for (int k = 0; k < 27; ++k) {
        const int d[3] = {k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1};
        int b = 0, bits = 0, stride = 1;
        for (int axis = 0; axis < 3; ++axis, stride *= 3) {
          const int t = ((c >> axis) & 1) + d[axis];  // -1 .. 2
          b += ((t + 2) / 2) * stride;                // block offset -1..1, stored as 0..2
          bits |= ((t + 2) & 1) << axis;
        }
        block[c][k] = uint8_t(b);
        child[c][k] = uint8_t(bits);
      }
  }
};
const NeighbourTable kNeighbourTable;

}  // namespace

void OctreeLayer::neighbours27(uint32_t n, uint32_t out[27]) const {
  const uint32_t c = n & 7;
  const std::array<uint32_t, 27>& nb = neighbour_blocks[n >> 3];
  for (int k = 0; k < 27; ++k) {
    const uint32_t b = nb[kNeighbourTable.block[c][k]];
    out[k] = b == kNoNode ? kNoNode : 8 * b + kNeighbourTable.child[c][k];
  }
}

void gather_block(const OctreeLayer& layer, uint32_t b, const std::vector<double>& field,
                  double local[6][6][6]) {
  const std::array<uint32_t, 27>& nb = layer.neighbour_blocks[b];
  const size_t known_blocks = field.size() / 8;
  for (int bz = 0; bz < 3; ++bz)
    for (int by = 0; by < 3; ++by)
      for (int bx = 0; bx < 3; ++bx) {
        const uint32_t block = nb[size_t(bz * 9 + by * 3 + bx)];
        const bool known = block != kNoNode && block < known_blocks;
        for (uint32_t c = 0; c < 8; ++c)
          local[2 * bz + (c >> 2)][2 * by + ((c >> 1) & 1)][2 * bx + (c & 1)] =
              known ? field[8 * block + c] : 0.0;
      }
}

namespace {

// The two-scale relation of the degree-2 B-spline, per axis: a child with bit 0 (coordinate
// 2m) takes its parent's neighbours m-1 (1/4) and m (3/4), a child with bit 1 (2m+1) takes m
// (3/4) and m+1 (1/4). Per child, the 8 taps among the parent's 27 neighbours.
struct ChildTaps {
  int neighbour[8][8];  // [child][tap]: index into the parent's 27 neighbours
  double weight[8][8];
  ChildTaps() {
    const int offset[2][2] = {{-1, 0}, {0, 1}};
    const double w[2][2] = {{0.25, 0.75}, {0.75, 0.25}};
    for (int c = 0; c < 8; ++c) {
      const int bx = c & 1, by = (c >> 1) & 1, bz = c >> 2;
      int t = 0;
      for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i, ++t) {
            neighbour[c][t] =
                (offset[bz][k] + 1) * 9 + (offset[by][j] + 1) * 3 + (offset[bx][i] + 1);
            weight[c][t] = w[bx][i] * w[by][j] * w[bz][k];
          }
    }
  }
};
const ChildTaps kChildTaps;

// The parent's 27 neighbours (kNoNode where absent), offsets -1..1, x fastest.
void parent_neighbours(const OctreeLayer& coarse_layer, uint32_t parent, uint32_t out[27]) {
  coarse_layer.neighbours27(parent, out);
}

}  // namespace

void prolong(const OctreeLayer& coarse_layer, const std::vector<const std::vector<double>*>& coarse,
             const OctreeLayer& fine_layer, const std::vector<std::vector<double>*>& fine) {
  for (std::vector<double>* f : fine) f->assign(fine_layer.size(), 0.0);
  uint32_t nb[27];
  double value[27];
  for (uint32_t b = 0; b < fine_layer.blocks(); ++b) {
    parent_neighbours(coarse_layer, fine_layer.parent[b], nb);
    for (size_t f = 0; f < coarse.size(); ++f) {
      const std::vector<double>& from = *coarse[f];
      for (int k = 0; k < 27; ++k) value[k] = nb[k] < from.size() ? from[nb[k]] : 0.0;
      double* to = fine[f]->data() + 8 * b;
      for (int c = 0; c < 8; ++c) {
        double sum = 0;
        for (int t = 0; t < 8; ++t)
          sum += kChildTaps.weight[c][t] * value[kChildTaps.neighbour[c][t]];
        to[c] = sum;
      }
    }
  }
}

void prolong(const OctreeLayer& coarse_layer, const std::vector<double>& coarse,
             const OctreeLayer& fine_layer, std::vector<double>& fine) {
  prolong(coarse_layer, std::vector<const std::vector<double>*>{&coarse}, fine_layer,
          std::vector<std::vector<double>*>{&fine});
}

void restrict_to_coarser(const OctreeLayer& fine_layer, const std::vector<double>& fine,
                         const OctreeLayer& coarse_layer, std::vector<double>& coarse) {
  coarse.resize(coarse_layer.size(), 0.0);
  uint32_t nb[27];
  for (uint32_t b = 0; b < fine_layer.blocks(); ++b) {
    bool any = false;
    for (uint32_t c = 0; c < 8 && !any; ++c) any = fine[8 * b + c] != 0;
    if (!any) continue;
    parent_neighbours(coarse_layer, fine_layer.parent[b], nb);
    for (int c = 0; c < 8; ++c) {
      const double v = fine[8 * b + uint32_t(c)];
      if (v == 0) continue;
      for (int t = 0; t < 8; ++t) {
        const uint32_t n = nb[kChildTaps.neighbour[c][t]];
        if (n != kNoNode) coarse[n] += kChildTaps.weight[c][t] * v;
      }
    }
  }
}

}  // namespace polylab
