#include "core/repair/components.h"

#include <algorithm>

#include "core/mesh/measures.h"
#include "core/mesh/topology.h"

namespace polylab {

namespace {

// Deletes the faces of the components not kept (whole components, so no vertex is left
// between a kept and a deleted fan), then vertices without faces.
LargestComponentReport keep_components(HalfedgeMesh& mesh, const Components& c,
                                       const std::vector<char>& keep) {
  LargestComponentReport report;
  const size_t vertices_before = mesh.n_vertices();
  for (size_t i = 0; i < c.count; ++i) report.removed_components += !keep[i];
  for (FaceId f : mesh.faces()) {
    const uint32_t comp = c.vertex_component[mesh.to_vertex(mesh.halfedge(f)).idx()];
    if (!keep[comp]) {
      mesh.delete_face(f);
      ++report.removed_faces;
    }
  }
  for (VertexId v : mesh.vertices())
    if (mesh.is_isolated(v)) mesh.mark_deleted(v);
  report.removed_vertices = vertices_before - mesh.n_vertices();
  mesh.garbage_collection();
  return report;
}

}  // namespace

LargestComponentReport keep_largest_component(HalfedgeMesh& mesh) {
  const Components c = connected_components(mesh);
  if (c.count == 0) return {};
  size_t best = 0;
  for (size_t i = 1; i < c.count; ++i)
    if (c.info[i].faces > c.info[best].faces) best = i;
  std::vector<char> keep(c.count, 0);
  keep[best] = 1;
  return keep_components(mesh, c, keep);
}

LargestComponentReport remove_small_components(HalfedgeMesh& mesh, double min_area_ratio) {
  const Components c = connected_components(mesh);
  if (c.count < 2 || !(min_area_ratio > 0)) return {};
  std::vector<double> area(c.count, 0.0);
  for (FaceId f : mesh.faces())
    area[c.vertex_component[mesh.to_vertex(mesh.halfedge(f)).idx()]] += face_area(mesh, f);
  const double largest = *std::max_element(area.begin(), area.end());
  std::vector<char> keep(c.count, 0);
  for (size_t i = 0; i < c.count; ++i) keep[i] = area[i] >= min_area_ratio * largest;
  return keep_components(mesh, c, keep);
}

}  // namespace polylab
