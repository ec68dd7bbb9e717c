#include "core/subdivision/midpoint.h"

#include "core/mesh/measures.h"

namespace polylab {

namespace {

HalfedgeMesh midpoint_level(const HalfedgeMesh& m, LevelState& state, const SubdivisionParams&,
                            Progress& progress) {
  const bool triangles = m.is_triangle_mesh();
  Refinement r(m, triangles ? Refinement::Split::Triangles : Refinement::Split::Quads);
  for (EdgeId e : m.edges())
    r.positions[r.edge_point(e)] = (m.position(m.vertex(e, 0)) + m.position(m.vertex(e, 1))) / 2;
  if (!triangles)
    for (FaceId f : m.faces()) r.positions[r.face_point(f)] = face_centroid(m, f);
  progress.step(0.4, "midpoints");
  return r.build(state, progress);
}

}  // namespace

HalfedgeMesh subdivide_midpoint(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                Progress& progress) {
  require_faces(mesh, 0, "Midpoint subdivision");
  return subdivide_levels(mesh, params, 4, progress, midpoint_level);
}

}  // namespace polylab
