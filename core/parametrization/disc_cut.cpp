#include "core/parametrization/disc_cut.h"

#include <algorithm>
#include <queue>
#include <stdexcept>

#include "core/geometry/disjoint_sets.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"

namespace polylab {

namespace {

// Shortest-path trees from the given roots at once (Dijkstra over edge lengths): each vertex
// gets its distance and the halfedge from its parent to it.
struct PathTree {
  std::vector<double> distance;
  std::vector<HalfedgeId> parent;
};

PathTree shortest_path_tree(const HalfedgeMesh& mesh, const std::vector<VertexId>& roots) {
  PathTree tree;
  tree.distance.assign(mesh.vertices_size(), INFINITY);
  tree.parent.assign(mesh.vertices_size(), HalfedgeId());
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (VertexId r : roots) {
    tree.distance[r.idx()] = 0;
    queue.push({0.0, r.idx()});
  }
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > tree.distance[v]) continue;
    for (HalfedgeId h : mesh.halfedges(VertexId(v))) {
      const VertexId w = mesh.to_vertex(h);
      const double dw = d + (mesh.position(w) - mesh.position(VertexId(v))).norm();
      if (dw < tree.distance[w.idx()]) {
        tree.distance[w.idx()] = dw;
        tree.parent[w.idx()] = h;
        queue.push({dw, w.idx()});
      }
    }
  }
  return tree;
}

// Marks the tree path from v to its root.
void mark_path_to_root(const HalfedgeMesh& mesh, const PathTree& tree, VertexId v,
                       std::vector<char>& cut) {
  while (tree.parent[v.idx()].is_valid()) {
    const HalfedgeId h = tree.parent[v.idx()];
    cut[mesh.edge(h).idx()] = 1;
    v = mesh.from_vertex(h);
  }
}

}  // namespace

DiscCut cut_to_discs(const HalfedgeMesh& mesh, Progress& progress) {
  if (mesh.has_garbage()) throw std::logic_error("cut_to_discs: collect garbage first");
  if (!mesh.is_triangle_mesh())
    throw InputError("parametrization needs triangles; run mesh.triangulate first");
  const Components components = connected_components(mesh);
  const auto loops = boundary_loops(mesh);
  const uint32_t nf = uint32_t(mesh.faces_size());

  // Per component: its boundary loops, and a root (on its first boundary loop, or for a
  // closed component the vertex farthest from its first vertex, an end of a long path).
  std::vector<uint32_t> loop_of(mesh.halfedges_size(), kNone);
  std::vector<std::vector<uint32_t>> component_loops(components.count);
  for (uint32_t l = 0; l < loops.size(); ++l) {
    for (HalfedgeId h : loops[l]) loop_of[h.idx()] = l;
    component_loops[components.vertex_component[mesh.to_vertex(loops[l][0]).idx()]].push_back(l);
  }
  std::vector<VertexId> root(components.count), first(components.count);
  std::vector<char> has_first(components.count, 0);
  for (VertexId v : mesh.vertices()) {
    const uint32_t c = components.vertex_component[v.idx()];
    if (mesh.is_isolated(v) || c >= components.count || has_first[c]) continue;
    first[c] = v;
    has_first[c] = 1;
  }
  {
    std::vector<VertexId> closed;
    for (uint32_t c = 0; c < components.count; ++c)
      if (component_loops[c].empty()) closed.push_back(first[c]);
    const PathTree from_first = shortest_path_tree(mesh, closed);
    std::vector<double> farthest(components.count, -1);
    for (VertexId v : mesh.vertices()) {
      const uint32_t c = components.vertex_component[v.idx()];
      if (c >= components.count) continue;
      if (!component_loops[c].empty()) {
        root[c] = mesh.to_vertex(loops[component_loops[c][0]][0]);
      } else if (from_first.distance[v.idx()] > farthest[c]) {
        farthest[c] = from_first.distance[v.idx()];
        root[c] = v;
      }
    }
  }
  progress.step(0.2, "cutting to discs");
  const PathTree tree = shortest_path_tree(mesh, root);
  std::vector<char> cut(mesh.edges_size(), 0), in_tree(mesh.edges_size(), 0);
  for (VertexId v : mesh.vertices())
    if (tree.parent[v.idx()].is_valid()) in_tree[mesh.edge(tree.parent[v.idx()]).idx()] = 1;

  // The cotree: a spanning tree of the faces (each boundary loop counts as one more face)
  // through edges not in the tree, taking the edges of longest loop first. The edges left
  // over close the shortest independent loops, 2g per component (Erickson and Whittlesey).
  auto loop_length = [&](EdgeId e) {
    return tree.distance[mesh.vertex(e, 0).idx()] + tree.distance[mesh.vertex(e, 1).idx()] +
           edge_length(mesh, e);
  };
  std::vector<EdgeId> cotree_candidates;
  for (EdgeId e : mesh.edges())
    if (!in_tree[e.idx()]) cotree_candidates.push_back(e);
  std::vector<double> length(mesh.edges_size());
  for (EdgeId e : cotree_candidates) length[e.idx()] = loop_length(e);
  std::stable_sort(cotree_candidates.begin(), cotree_candidates.end(),
                   [&](EdgeId a, EdgeId b) { return length[a.idx()] > length[b.idx()]; });
  DisjointSets dual(nf + loops.size());
  auto dual_node = [&](HalfedgeId h) {
    return mesh.is_boundary(h) ? nf + loop_of[h.idx()] : mesh.face(h).idx();
  };
  std::vector<char> has_loops(components.count, 0);
  for (EdgeId e : cotree_candidates) {
    const uint32_t a = dual.find(dual_node(mesh.halfedge(e, 0)));
    const uint32_t b = dual.find(dual_node(mesh.halfedge(e, 1)));
    if (a != b) {
      dual.unite(a, b);
      continue;
    }
    cut[e.idx()] = 1;
    mark_path_to_root(mesh, tree, mesh.vertex(e, 0), cut);
    mark_path_to_root(mesh, tree, mesh.vertex(e, 1), cut);
    has_loops[components.vertex_component[mesh.vertex(e, 0).idx()]] = 1;
  }
  // Every boundary other than the root's joins the root by its shortest path; a closed sphere
  // is slit along the path from the root to the vertex farthest from it.
  std::vector<VertexId> far_end(components.count);
  std::vector<double> far_distance(components.count, -1);
  for (VertexId v : mesh.vertices()) {
    const uint32_t c = components.vertex_component[v.idx()];
    if (c < components.count && tree.distance[v.idx()] > far_distance[c]) {
      far_distance[c] = tree.distance[v.idx()];
      far_end[c] = v;
    }
  }
  for (uint32_t c = 0; c < components.count; ++c) {
    const auto& own = component_loops[c];
    for (size_t k = 1; k < own.size(); ++k) {
      VertexId nearest = mesh.to_vertex(loops[own[k]][0]);
      for (HalfedgeId h : loops[own[k]])
        if (tree.distance[mesh.to_vertex(h).idx()] < tree.distance[nearest.idx()])
          nearest = mesh.to_vertex(h);
      mark_path_to_root(mesh, tree, nearest, cut);
    }
    if (own.empty() && !has_loops[c]) mark_path_to_root(mesh, tree, far_end[c], cut);
  }
  // Prune the branches that dead-end (tree paths past the point where loops meet): they
  // would only lengthen the seams. Boundary edges count toward a vertex's degree, and the
  // slit of a closed sphere is kept.
  {
    std::vector<uint32_t> degree(mesh.vertices_size(), 0);
    for (EdgeId e : mesh.edges())
      if (cut[e.idx()] || mesh.is_boundary(e))
        for (int i = 0; i < 2; ++i) ++degree[mesh.vertex(e, i).idx()];
    std::vector<VertexId> leaves;
    for (VertexId v : mesh.vertices()) {
      const uint32_t c = components.vertex_component[v.idx()];
      const bool slit = c < components.count && component_loops[c].empty() && !has_loops[c];
      if (degree[v.idx()] == 1 && !slit) leaves.push_back(v);
    }
    while (!leaves.empty()) {
      const VertexId v = leaves.back();
      leaves.pop_back();
      for (HalfedgeId h : mesh.halfedges(v)) {
        const EdgeId e = mesh.edge(h);
        if (!cut[e.idx()] || mesh.is_boundary(e)) continue;
        cut[e.idx()] = 0;
        --degree[v.idx()];
        const VertexId w = mesh.to_vertex(h);
        if (--degree[w.idx()] == 1) leaves.push_back(w);
        break;
      }
    }
  }
  progress.step(0.6, "cutting to discs");

  // Corners that no cut separates share a wedge: join the two corners at each end of every
  // uncut interior edge.
  DiscCut result;
  DisjointSets wedges(mesh.halfedges_size());
  for (EdgeId e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    if (cut[e.idx()]) {
      result.seam_edges.push_back(e);
      continue;
    }
    const HalfedgeId h0 = mesh.halfedge(e, 0), h1 = mesh.halfedge(e, 1);
    wedges.unite(h0.idx(), mesh.prev(h1).idx());
    wedges.unite(h1.idx(), mesh.prev(h0).idx());
  }
  result.corner_chart.assign(mesh.halfedges_size(), kNone);
  result.corner_vertex.assign(mesh.halfedges_size(), kNone);
  std::vector<uint32_t> wedge_vertex(mesh.halfedges_size(), kNone);
  std::vector<PolygonSoup> soups(components.count);
  std::vector<std::vector<uint32_t>> origins(components.count);
  for (FaceId f : mesh.faces()) {
    const uint32_t c = components.vertex_component[mesh.to_vertex(mesh.halfedge(f)).idx()];
    PolygonSoup& soup = soups[c];
    for (HalfedgeId h : mesh.halfedges(f)) {
      const HalfedgeId corner = mesh.prev(h);  // the corner at h's from-vertex
      const uint32_t w = wedges.find(corner.idx());
      if (wedge_vertex[w] == kNone) {
        wedge_vertex[w] = uint32_t(soup.positions.size());
        soup.positions.push_back(mesh.position(mesh.to_vertex(corner)));
        origins[c].push_back(mesh.to_vertex(corner).idx());
      }
      soup.face_vertices.push_back(wedge_vertex[w]);
      result.corner_chart[corner.idx()] = c;
      result.corner_vertex[corner.idx()] = wedge_vertex[w];
    }
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  }
  for (uint32_t c = 0; c < components.count; ++c) {
    if (soups[c].face_vertices.empty()) {  // a component of bare edges: nothing to flatten
      result.charts.push_back({});
      continue;
    }
    BuildResult built = build_mesh(soups[c], {NonManifoldPolicy::Reject});
    const auto chart_loops = boundary_loops(built.mesh);
    if (chart_loops.size() != 1 || euler_characteristic(built.mesh) != 1)
      throw InputError("could not cut component " + std::to_string(c) +
                       " into a disc; is the mesh manifold? (run mesh.clean first)");
    result.wedges += built.mesh.n_vertices();
    result.charts.push_back({std::move(built.mesh), std::move(origins[c])});
  }
  progress.step(1.0, "cutting to discs");
  return result;
}

}  // namespace polylab
