#include "core/mesh/locality.h"

#include <algorithm>

#include "core/geometry/morton.h"

namespace polylab {

namespace {

// The elements (each given by its index and the rank of its first vertex) in rank order, ties
// in index order: a counting sort.
std::vector<uint32_t> by_first_vertex(const std::vector<std::pair<uint32_t, uint32_t>>& ranked,
                                      size_t vertices) {
  std::vector<uint32_t> start(vertices + 1, 0), order(ranked.size());
  for (const auto& [index, rank] : ranked) ++start[rank + 1];
  for (size_t r = 0; r < vertices; ++r) start[r + 1] += start[r];
  for (const auto& [index, rank] : ranked) order[start[rank]++] = index;
  return order;
}

}  // namespace

void order_for_locality(HalfedgeMesh& mesh) {
  std::vector<uint32_t> live;
  std::vector<Vec3> points;
  for (VertexId v : mesh.vertices()) {
    live.push_back(v.idx());
    points.push_back(mesh.position(v));
  }
  std::vector<uint32_t> vertex_order = morton_order(points);
  std::vector<uint32_t> rank(mesh.vertices_size(), 0);
  for (uint32_t i = 0; i < vertex_order.size(); ++i) {
    vertex_order[i] = live[vertex_order[i]];
    rank[vertex_order[i]] = i;
  }
  std::vector<std::pair<uint32_t, uint32_t>> ranked;
  for (EdgeId e : mesh.edges())
    ranked.emplace_back(e.idx(),
                        std::min(rank[mesh.vertex(e, 0).idx()], rank[mesh.vertex(e, 1).idx()]));
  const std::vector<uint32_t> edge_order = by_first_vertex(ranked, vertex_order.size());
  ranked.clear();
  for (FaceId f : mesh.faces()) {
    uint32_t first = UINT32_MAX;
    for (VertexId v : mesh.vertices(f)) first = std::min(first, rank[v.idx()]);
    ranked.emplace_back(f.idx(), first);
  }
  const std::vector<uint32_t> face_order = by_first_vertex(ranked, vertex_order.size());
  mesh.reorder(vertex_order, edge_order, face_order);
}

}  // namespace polylab
