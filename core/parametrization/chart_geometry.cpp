#include "core/parametrization/chart_geometry.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"

namespace polylab {

std::vector<VertexId> disc_boundary(const HalfedgeMesh& disc) {
  const auto loops = boundary_loops(disc);
  if (loops.size() != 1)
    throw InputError(
        "a fixed-boundary or free-boundary flattening needs a disc (one boundary "
        "loop); this chart has " +
        std::to_string(loops.size()));
  // Boundary halfedges run clockwise around the faces; walk the loop backwards.
  std::vector<VertexId> out;
  out.reserve(loops[0].size());
  for (auto it = loops[0].rbegin(); it != loops[0].rend(); ++it) out.push_back(disc.to_vertex(*it));
  return out;
}

void require_flattenable(const HalfedgeMesh& disc) {
  const double diagonal = bounding_box(disc).diagonal();
  const double min_length = 1e-12 * diagonal, min_area2 = 1e-12 * diagonal * diagonal;
  for (FaceId f : disc.faces()) {
    if (disc.valence(f) != 3)
      throw InputError("parametrization needs triangles; run mesh.triangulate first");
    const auto v = triangle_vertices(disc, f);
    const Vec3 &p0 = disc.position(v[0]), &p1 = disc.position(v[1]), &p2 = disc.position(v[2]);
    const double shortest = std::min({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
    if (!(shortest > min_length) || !((p1 - p0).cross(p2 - p0).norm() > min_area2))
      throw InputError("face " + std::to_string(f.idx()) +
                       " is degenerate (zero area or a zero-length edge), so it has no angles "
                       "to flatten; run mesh.clean first");
  }
}

std::array<Vec2, 3> planar_triangle(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const double l1 = e1.norm();
  const Vec3 x = e1 / l1;
  const double x2 = e2.dot(x);
  const double y2 = (e2 - x2 * x).norm();
  return {Vec2(0, 0), Vec2(l1, 0), Vec2(x2, y2)};
}

std::array<VertexId, 3> triangle_vertices(const HalfedgeMesh& mesh, FaceId f) {
  const HalfedgeId h = mesh.halfedge(f);
  return {mesh.from_vertex(h), mesh.to_vertex(h), mesh.to_vertex(mesh.next(h))};
}

void finish_flattening(const HalfedgeMesh& disc, std::vector<Vec2>& uv, const char* method) {
  for (const Vec2& p : uv)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw Error(std::string(method) +
                  ": the linear solve failed (the mesh may be too badly shaped); try "
                  "mesh.clean or another method");
  double area2 = 0;
  for (FaceId f : disc.faces()) {
    const auto v = triangle_vertices(disc, f);
    area2 += signed_area2(uv[v[0].idx()], uv[v[1].idx()], uv[v[2].idx()]);
  }
  if (area2 < 0)
    for (Vec2& p : uv) p.x() = 1 - p.x();  // keeps the unit square and circle in place
}

}  // namespace polylab
