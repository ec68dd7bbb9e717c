#include "core/isosurface/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/isosurface/cube_contours.h"
#include "core/mesh/build.h"

namespace polylab {

namespace {

constexpr uint32_t kUnset = UINT32_MAX;

// The vertex on each edge of a slice, by slot. A reset undoes only the slots set, which are a
// few percent of them, instead of clearing the whole slice for every slab.
struct EdgeSlots {
  explicit EdgeSlots(size_t n) : id(n, kUnset) {}
  template <class Make>
  uint32_t get(size_t slot, Make&& make) {
    if (id[slot] == kUnset) {
      id[slot] = make();
      set.push_back(slot);
    }
    return id[slot];
  }
  void reset() {
    for (size_t s : set) id[s] = kUnset;
    set.clear();
  }
  std::vector<uint32_t> id;
  std::vector<size_t> set;
};

}  // namespace

HalfedgeMesh marching_cubes(const ScalarGrid& grid, const MarchingCubesParams& params,
                            Progress& progress) {
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  if (nx < 2 || ny < 2 || nz < 2) throw InputError("marching cubes needs at least 2x2x2 nodes");
  const float iso = float(params.iso);
  PolygonSoup soup;
  // Vertex index of the crossing on each edge, for the node slices k (x and y edges, then z
  // edges up to slice k+1) and k+1: nodes of a slice are j * nx + i.
  const size_t slice = size_t(nx) * size_t(ny);
  EdgeSlots xy_low(2 * slice), xy_high(2 * slice), z_edges(slice);
  auto crossing = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    const float a = grid.values[grid.index(i0, j0, k0)], b = grid.values[grid.index(i1, j1, k1)];
    const double t = double(iso - a) / double(b - a);
    soup.positions.push_back(grid.node(i0, j0, k0) +
                             t * (grid.node(i1, j1, k1) - grid.node(i0, j0, k0)));
    return uint32_t(soup.positions.size() - 1);
  };
  std::vector<std::array<int, 3>> crossed;  // for on_slab
  CrossedCells cells(grid, iso);
  for (int k = 0; k + 1 < nz; ++k) {
    crossed.clear();
    progress.step(double(k) / (nz - 1), "marching cubes");
    xy_high.reset();
    z_edges.reset();
    cells.each(k, [&](int i, int j, int inside, const float* v) {
      if (params.on_slab) crossed.push_back({i, j, inside});
      const CubeContour& contour = cube_contour(v, inside);
      uint32_t id[12];
      for (int n = 0; n < contour.count; ++n) {
        const int e = contour.edges[n];
        const int c0 = kCubeEdge[e][0], c1 = kCubeEdge[e][1];
        const int i0 = i + (c0 & 1), j0 = j + ((c0 >> 1) & 1), k0 = (c0 >> 2) & 1;
        const int i1 = i + (c1 & 1), j1 = j + ((c1 >> 1) & 1), k1 = (c1 >> 2) & 1;
        const size_t at = size_t(j0) * nx + i0;
        EdgeSlots& slots = k0 != k1 ? z_edges : k0 ? xy_high : xy_low;
        const size_t slot = k0 == k1 && j0 != j1 ? slice + at : at;
        id[n] = slots.get(slot, [&] { return crossing(i0, j0, k + k0, i1, j1, k + k1); });
      }
      add_contour_triangles(contour, id, soup);
    });
    std::swap(xy_low, xy_high);
    if (params.on_slab) params.on_slab(k, crossed, soup.face_offsets.size() - 1);
  }
  progress.step(1.0, "marching cubes");
  return build_mesh(soup).mesh;
}

}  // namespace polylab
