#include "core/isosurface/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/isosurface/cube_contours.h"
#include "core/mesh/build.h"
#include "core/parallel/parallel_for.h"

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

// The triangles of slabs [k_begin, k_end), in a soup of their own. `low` and `high` list the
// vertices on the band's first and last node slices (edge slot, soup vertex), where it meets
// the bands below and above.
struct Band {
  PolygonSoup soup;
  std::vector<std::pair<size_t, uint32_t>> low, high;
};

void march_band(const ScalarGrid& grid, const MarchingCubesParams& params, int k_begin, int k_end,
                Band& band, Progress* progress) {
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const float iso = float(params.iso);
  PolygonSoup& soup = band.soup;
  // Vertex index of the crossing on each edge, for the node slices k (x and y edges, then z
  // edges up to slice k+1) and k+1: nodes of a slice are j * nx + i.
  const size_t slice = size_t(nx) * size_t(ny);
  EdgeSlots xy_low(2 * slice), xy_high(2 * slice), z_edges(slice);
  // Every edge runs from its lower corner (kCubeEdge), so the two cells of an edge compute
  // its crossing from the same operands: bands that meet give the same point.
  auto crossing = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    const float a = grid.values[grid.index(i0, j0, k0)], b = grid.values[grid.index(i1, j1, k1)];
    const double t = double(iso - a) / double(b - a);
    soup.positions.push_back(grid.node(i0, j0, k0) +
                             t * (grid.node(i1, j1, k1) - grid.node(i0, j0, k0)));
    return uint32_t(soup.positions.size() - 1);
  };
  auto slots_of = [](const EdgeSlots& slots) {
    std::vector<std::pair<size_t, uint32_t>> out;
    for (size_t s : slots.set) out.emplace_back(s, slots.id[s]);
    return out;
  };
  std::vector<std::array<int, 3>> crossed;  // for on_slab
  CrossedCells cells(grid, iso);
  for (int k = k_begin; k < k_end; ++k) {
    crossed.clear();
    if (progress) progress->step(double(k) / (nz - 1), "marching cubes");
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
    if (k == k_begin) band.low = slots_of(xy_low);
    if (k + 1 == k_end) band.high = slots_of(xy_high);
    std::swap(xy_low, xy_high);
    if (params.on_slab) params.on_slab(k, crossed, soup.face_offsets.size() - 1);
  }
}

// Slabs per band: fixed, so the bands and the merged result do not depend on the threads.
constexpr int kSlabsPerBand = 8;

}  // namespace

HalfedgeMesh marching_cubes(const ScalarGrid& grid, const MarchingCubesParams& params,
                            Progress& progress) {
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  if (nx < 2 || ny < 2 || nz < 2) throw InputError("marching cubes needs at least 2x2x2 nodes");
  const int slabs = nz - 1;
  // A trace is told of every slab in order, with the triangles so far: one band; so is one
  // thread, which would only pay for the welding. Either way the result is the same.
  const int per_band = params.on_slab || thread_count() == 1 ? slabs : kSlabsPerBand;
  std::vector<Band> bands(size_t((slabs + per_band - 1) / per_band));
  if (bands.size() == 1) {
    march_band(grid, params, 0, slabs, bands[0], &progress);
  } else {
    parallel_for(
        bands.size(), 1,
        [&](size_t begin, size_t end) {
          for (size_t b = begin; b < end; ++b)
            march_band(grid, params, int(b) * per_band, std::min(slabs, int(b + 1) * per_band),
                       bands[b], nullptr);
        },
        &progress, "marching cubes");
  }
  // The bands in order, each vertex on a band's first slice welded to the band below's (when
  // the cell below made it; a cell with an unknown corner did not): the vertices and triangles
  // come in the order one pass over all slabs makes them.
  PolygonSoup soup = std::move(bands[0].soup);
  std::vector<uint32_t> below(2 * size_t(nx) * size_t(ny), kUnset), global;
  for (size_t b = 1; b < bands.size(); ++b) {
    for (const auto& [slot, v] : bands[b - 1].high) below[slot] = v;
    const PolygonSoup& part = bands[b].soup;
    global.assign(part.positions.size(), kUnset);
    for (const auto& [slot, v] : bands[b].low) global[v] = below[slot];
    for (const auto& [slot, v] : bands[b - 1].high) below[slot] = kUnset;
    for (size_t v = 0; v < global.size(); ++v) {
      if (global[v] != kUnset) continue;
      global[v] = uint32_t(soup.positions.size());
      soup.positions.push_back(part.positions[v]);
    }
    for (uint32_t v : part.face_vertices) soup.face_vertices.push_back(global[v]);
    const uint32_t offset = soup.face_offsets.back();
    for (size_t f = 1; f < part.face_offsets.size(); ++f)
      soup.face_offsets.push_back(offset + part.face_offsets[f]);
    // The next band meets this one's last slice, in global numbers.
    for (auto& [slot, v] : bands[b].high) v = global[v];
  }
  progress.step(1.0, "marching cubes");
  return build_mesh(soup).mesh;
}

}  // namespace polylab
