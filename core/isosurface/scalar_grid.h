// A scalar field sampled at the nodes of a regular grid: the input of isosurface extraction.
// NaN marks nodes where the field is unknown (outside a narrow band); cells touching one are
// skipped.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include "core/error.h"
#include "core/geometry/bbox.h"
#include "core/mesh/halfedge_mesh.h"
#include "core/parallel/parallel_for.h"

namespace polylab {

struct ScalarGrid {
  Vec3 origin = Vec3::Zero();  // position of node (0, 0, 0)
  double cell = 1;             // spacing of the nodes
  int nx = 0, ny = 0, nz = 0;  // nodes along each axis
  std::vector<float> values;   // nx * ny * nz, x fastest

  size_t index(int i, int j, int k) const {
    return (size_t(k) * size_t(ny) + size_t(j)) * size_t(nx) + size_t(i);
  }
  Vec3 node(int i, int j, int k) const { return origin + cell * Vec3(i, j, k); }
  size_t size() const { return size_t(nx) * size_t(ny) * size_t(nz); }
};

/// Calls body(i, j, k, n) for every node, n = grid.index(i, j, k), with the slices shared out
/// to the threads (core/parallel): body may write node n's own outputs only, and must be safe
/// to call from several threads at once (scratch it needs is its own, e.g. thread_local).
/// Progress per slice.
template <class Body>
void for_each_node(const ScalarGrid& grid, Progress& progress, const char* stage, Body&& body) {
  parallel_for(
      size_t(grid.nz), 1,
      [&](size_t begin, size_t end) {
        for (int k = int(begin); k < int(end); ++k)
          for (int j = 0; j < grid.ny; ++j)
            for (int i = 0; i < grid.nx; ++i) body(i, j, k, grid.index(i, j, k));
      },
      &progress, stage);
}

/// The cells of a grid that the surface value = iso crosses, slab by slab: those whose corners
/// are all known (not NaN) and not all on one side. Each node of the two slices of a slab gets a
/// byte (bit 0: below iso; bit 1: unknown), and a cell's case is assembled from two columns of
/// four such bytes, the first shared with the cell before it; only crossed cells read their
/// floats. Runs of eight cells with all 36 bytes alike are skipped a word at a time, and slabs
/// asked for in order classify each slice once. Corner c of cell (i, j, k) is at offset
/// (c & 1, c >> 1 & 1, c >> 2 & 1).
class CrossedCells {
 public:
  CrossedCells(const ScalarGrid& g, float iso)
      : g_(g), iso_(iso), slice_(size_t(g.nx) * size_t(g.ny)), low_(slice_), high_(slice_) {}

  /// Calls f(i, j, inside, v) for every crossed cell of slab k, in order of j then i: `inside`
  /// has bit c set for each corner c below iso, and v[c] is corner c's value minus iso.
  template <class F>
  void each(int k, F&& f) {
    if (high_slice_ == k) {
      std::swap(low_, high_);
    } else {
      classify(k, low_);
    }
    classify(k + 1, high_);
    high_slice_ = k + 1;
    const int nx = g_.nx;
    for (int j = 0; j + 1 < g_.ny; ++j) {
      const uint8_t *a = &low_[size_t(j) * nx], *b = a + nx;
      const uint8_t *c = &high_[size_t(j) * nx], *d = c + nx;
      auto column = [&](int i) { return unsigned(a[i] | b[i] << 2 | c[i] << 4 | d[i] << 6); };
      unsigned left = column(0);
      for (int i = 0; i + 1 < nx;) {
        // Cells i .. i + 7 read the columns i .. i + 8: skip them when those are all outside
        // or all inside.
        if (i + 9 <= nx && (left == 0 || left == 0x55u)) {
          const uint64_t same = left == 0 ? 0 : 0x0101010101010101ull;
          if (((word(a + i + 1) ^ same) | (word(b + i + 1) ^ same) | (word(c + i + 1) ^ same) |
               (word(d + i + 1) ^ same)) == 0) {
            i += 8;
            continue;  // `left`, column i, is unchanged
          }
        }
        const unsigned right = column(i + 1);
        const unsigned inside = (left & 0x55u) | (right & 0x55u) << 1;
        const bool unknown = ((left | right) & 0xAAu) != 0;
        left = right;
        if (!unknown && inside != 0 && inside != 255) {
          float v[8];
          for (int corner = 0; corner < 8; ++corner)
            v[corner] = g_.values[g_.index(i + (corner & 1), j + ((corner >> 1) & 1),
                                           k + ((corner >> 2) & 1))] -
                        iso_;
          f(i, j, int(inside), v);
        }
        ++i;
      }
    }
  }

 private:
  static uint64_t word(const uint8_t* bytes) {
    uint64_t w;
    std::memcpy(&w, bytes, sizeof w);
    return w;
  }
  void classify(int k, std::vector<uint8_t>& flags) const {
    const float* values = &g_.values[g_.index(0, 0, k)];
    for (size_t n = 0; n < slice_; ++n) {
      const float x = values[n];
      flags[n] = x < iso_ ? 1 : x == x ? 0 : 2;
    }
  }
  const ScalarGrid& g_;
  const float iso_;
  const size_t slice_;
  std::vector<uint8_t> low_, high_;
  int high_slice_ = -1;  // the slice classified in high_
};

/// A grid over `box` with `resolution` cells along its longest side and `margin` extra cells on
/// every side, values NaN. InputError for an empty box or a resolution outside [2, 1024].
ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin = 2);
/// The same cells (`resolution` along box's longest side), the grid grown to cover `cover` too.
ScalarGrid grid_over(const BoundingBox& box, int resolution, int margin, const BoundingBox& cover);

/// Fills every node with field(position), slices in parallel: `field` must be safe to call from
/// several threads at once. Progress per slice.
void sample_field(ScalarGrid& grid, const std::function<double(const Vec3&)>& field,
                  Progress& progress);

}  // namespace polylab
