#include "core/subdivision/loop.h"

#include <cmath>

namespace polylab {

double loop_beta(size_t n) {
  const double c = 3.0 / 8.0 + std::cos(2 * M_PI / double(n)) / 4;
  return (5.0 / 8.0 - c * c) / double(n);
}

namespace {

HalfedgeMesh loop_level(const HalfedgeMesh& m, LevelState& state, const SubdivisionParams& params,
                        Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  const std::vector<VertexClass> classes = classify_vertices(m, sharp, params.boundary);
  Refinement r(m, Refinement::Split::Triangles);

  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const VertexClass& c = classes[v.idx()];
    const Vec3& p = m.position(v);
    Vec3 q = p;
    if (c.rule == VertexRule::Smooth || c.rule == VertexRule::Dart) {
      Vec3 ring = Vec3::Zero();
      size_t n = 0;
      for (VertexId w : m.vertices(v)) ring += m.position(w), ++n;
      const double beta = loop_beta(n);
      q = (1 - double(n) * beta) * p + beta * ring;
    } else if (c.rule == VertexRule::Crease) {
      q = crease_vertex_point(m, v, c);
    }
    r.positions[r.vertex(v)] = q;
  }
  progress.step(0.2, "vertex points");

  for (EdgeId e : m.edges()) {
    const HalfedgeId h = m.halfedge(e, 0);
    const VertexId a = m.to_vertex(h), b = m.from_vertex(h);
    const Vec3 &pa = m.position(a), &pb = m.position(b);
    const VertexClass &ca = classes[a.idx()], &cb = classes[b.idx()];
    Vec3 q;
    const bool dart = ca.rule == VertexRule::Dart || cb.rule == VertexRule::Dart;
    if (!m.is_boundary(e) && (!sharp[e.idx()] || dart)) {
      const Vec3& pc = m.position(m.to_vertex(m.next(h)));
      const Vec3& pd = m.position(m.to_vertex(m.next(m.opposite(h))));
      q = 0.375 * (pa + pb) + 0.125 * (pc + pd);
    } else {
      // A crease edge: a cubic B-spline's midpoint, unless exactly one end is a regular crease
      // vertex and the other an end of the crease curve (a corner or a non-regular crease).
      const bool ra = ca.rule == VertexRule::Crease && ca.regular_crease;
      const bool rb = cb.rule == VertexRule::Crease && cb.regular_crease;
      const bool end_a = ca.rule == VertexRule::Corner || (ca.rule == VertexRule::Crease && !ra);
      const bool end_b = cb.rule == VertexRule::Corner || (cb.rule == VertexRule::Crease && !rb);
      if (params.boundary == SubdivisionBoundary::Smooth && ra && end_b)
        q = 0.625 * pa + 0.375 * pb;
      else if (params.boundary == SubdivisionBoundary::Smooth && rb && end_a)
        q = 0.375 * pa + 0.625 * pb;
      else
        q = 0.5 * (pa + pb);
    }
    r.positions[r.edge_point(e)] = q;
  }
  progress.step(0.4, "edge points");

  return r.build(state, progress);
}

}  // namespace

HalfedgeMesh subdivide_loop(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                            Progress& progress) {
  require_faces(mesh, 3, "Loop subdivision");
  return subdivide_levels(mesh, params, 4, progress, loop_level);
}

}  // namespace polylab
