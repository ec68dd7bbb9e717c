#include "core/subdivision/catmull_clark.h"

#include <cmath>

#include "core/mesh/measures.h"

namespace polylab {

namespace {

HalfedgeMesh catmull_clark_level(const HalfedgeMesh& m, LevelState& state,
                                 const SubdivisionParams& params, Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  const std::vector<VertexClass> classes = classify_vertices(m, sharp, params.boundary);
  Refinement r(m, Refinement::Split::Quads);

  for (FaceId f : m.faces()) r.positions[r.face_point(f)] = face_centroid(m, f);
  progress.step(0.1, "face points");

  for (EdgeId e : m.edges()) {
    const Vec3 mid = (m.position(m.vertex(e, 0)) + m.position(m.vertex(e, 1))) / 2;
    r.positions[r.edge_point(e)] = sharp[e.idx()]
                                       ? mid
                                       : (mid + (r.positions[r.face_point(m.face(e, 0))] +
                                                 r.positions[r.face_point(m.face(e, 1))]) /
                                                    2) /
                                             2;
  }
  progress.step(0.25, "edge points");

  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const VertexClass& c = classes[v.idx()];
    const Vec3& p = m.position(v);
    Vec3 q = p;
    if (c.rule == VertexRule::Smooth || c.rule == VertexRule::Dart) {
      // (F + 2R + (n - 3) v) / n: F the mean of the face points, R of the edge midpoints.
      Vec3 faces = Vec3::Zero(), mids = Vec3::Zero();
      double n = 0;
      for (HalfedgeId h : m.halfedges(v)) {
        faces += r.positions[r.face_point(m.face(h))];
        mids += (p + m.position(m.to_vertex(h))) / 2;
        n += 1;
      }
      q = (faces / n + 2 * mids / n + (n - 3) * p) / n;
    } else if (c.rule == VertexRule::Crease) {
      q = crease_vertex_point(m, v, c);
    }
    r.positions[r.vertex(v)] = q;
  }
  progress.step(0.4, "vertex points");

  return r.build(state, progress);
}

}  // namespace

HalfedgeMesh subdivide_catmull_clark(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                     Progress& progress) {
  require_faces(mesh, 0, "Catmull-Clark subdivision");
  return subdivide_levels(mesh, params, 4, progress, catmull_clark_level);
}

}  // namespace polylab
