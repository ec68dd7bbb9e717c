#include "core/subdivision/doo_sabin.h"

#include <cmath>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"

namespace polylab {

namespace {

HalfedgeMesh doo_sabin_level(const HalfedgeMesh& m, LevelState& state,
                             const SubdivisionParams& params, Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  const bool fixed = params.boundary == SubdivisionBoundary::Fixed;
  PolygonSoup soup;
  // Every new point is an affine combination of face corners (halfedge h: the corner at its
  // head in its face); the attributes follow by the same weights, UVs in that face's chart.
  std::vector<std::vector<std::pair<HalfedgeId, double>>> made_of;
  auto add = [&](std::vector<std::pair<HalfedgeId, double>> combination) {
    Vec3 p = Vec3::Zero();
    for (const auto& [h, w] : combination) p += w * m.position(m.to_vertex(h));
    soup.positions.push_back(p);
    made_of.push_back(std::move(combination));
    return uint32_t(soup.positions.size() - 1);
  };
  // The point of every face corner, by the halfedge pointing to it: alpha_ii = 1/4 + 5/(4n),
  // alpha_ij = (3 + 2 cos(2 pi (i - j) / n)) / (4n).
  std::vector<uint32_t> corner(m.halfedges_size(), 0);
  for (FaceId f : m.faces()) {
    std::vector<HalfedgeId> hs;
    for (HalfedgeId h : m.halfedges(f)) hs.push_back(h);
    const size_t n = hs.size();
    for (size_t i = 0; i < n; ++i) {
      std::vector<std::pair<HalfedgeId, double>> combination;
      for (size_t j = 0; j < n; ++j) {
        const double w = i == j ? 0.25 + 5.0 / (4.0 * double(n))
                                : (3 + 2 * std::cos(2 * M_PI * double(i + n - j) / double(n))) /
                                      (4.0 * double(n));
        combination.emplace_back(hs[j], w);
      }
      corner[hs[i].idx()] = add(std::move(combination));
    }
  }
  // Two points on every boundary edge (Chaikin's 3/4 and 1/4), or its midpoint when fixed:
  // by the boundary halfedge, the point near its tail first.
  std::vector<uint32_t> near_tail(m.halfedges_size(), 0), near_head(m.halfedges_size(), 0);
  for (HalfedgeId h : m.halfedges()) {
    if (!m.is_boundary(h)) continue;
    // The face inside: its corner at h's tail a is opposite(h), at its head b prev(opposite(h)).
    const HalfedgeId at_a = m.opposite(h), at_b = m.prev(at_a);
    if (fixed) {
      near_tail[h.idx()] = near_head[h.idx()] = add({{at_a, 0.5}, {at_b, 0.5}});
    } else {
      near_tail[h.idx()] = add({{at_a, 0.75}, {at_b, 0.25}});
      near_head[h.idx()] = add({{at_a, 0.25}, {at_b, 0.75}});
    }
  }
  std::vector<uint32_t> kept(m.vertices_size(), 0);  // boundary vertices a fixed boundary keeps
  if (fixed)
    for (VertexId v : m.vertices())
      if (m.is_boundary(v)) kept[v.idx()] = add({{m.opposite(m.halfedge(v)), 1.0}});
  progress.step(0.3, "corner points");

  std::vector<uint32_t> face;
  auto emit = [&]() {
    soup.add_face(face.begin(), face.end());
    face.clear();
  };
  // F-faces: the corner points of every face, in its order.
  for (FaceId f : m.faces()) {
    for (HalfedgeId h : m.halfedges(f)) face.push_back(corner[h.idx()]);
    emit();
  }
  // E-faces: across every edge a -> b (face f on the left, g on the right):
  // (g's corner at a, g's at b, f's at b, f's at a); a boundary edge's curve points stand in
  // for g's corners.
  for (EdgeId e : m.edges()) {
    HalfedgeId h = m.halfedge(e, 0);
    if (m.is_boundary(h)) h = m.opposite(h);
    const HalfedgeId o = m.opposite(h);
    const uint32_t f_at_a = corner[m.prev(h).idx()], f_at_b = corner[h.idx()];
    if (m.is_boundary(o)) {
      // o runs b -> a: its point near the tail is near b.
      face = {near_head[o.idx()], near_tail[o.idx()], f_at_b, f_at_a};
      if (fixed) face.erase(face.begin());
    } else {
      face = {corner[o.idx()], corner[m.prev(o).idx()], f_at_b, f_at_a};
    }
    emit();
  }
  // V-faces: the corner points around every vertex, counter-clockwise; at a boundary vertex
  // closed by the curve points on its two boundary edges (and the vertex itself when fixed).
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const HalfedgeId start = m.halfedge(v);  // the outgoing boundary halfedge, if there is one
    const bool boundary = m.is_boundary(start);
    // At a boundary vertex: from the incoming boundary edge's point next to v, over the faces,
    // to the outgoing one's (and v itself when fixed).
    if (boundary) face.push_back(near_head[m.prev(start).idx()]);
    HalfedgeId h = boundary ? m.ccw_rotated(start) : start;
    do {
      face.push_back(corner[m.prev(h).idx()]);
      h = m.ccw_rotated(h);
    } while (h != start);
    if (boundary) {
      face.push_back(near_tail[start.idx()]);
      if (fixed) face.push_back(kept[v.idx()]);
    }
    emit();
  }
  progress.step(0.6, "faces");
  auto combine = [&](auto value, const std::vector<std::pair<HalfedgeId, double>>& c) {
    auto sum = decltype(value(c[0].first))::Zero().eval();
    for (const auto& [h, w] : c) sum += w * value(h);
    return sum;
  };
  if (const auto htex = m.get_halfedge_property<Vec2>("h:texcoord"))
    for (uint32_t v : soup.face_vertices)
      soup.corner_texcoords.push_back(combine([&](HalfedgeId h) { return htex[h]; }, made_of[v]));
  if (const auto t = m.get_vertex_property<Vec2>("v:texcoord"))
    for (const auto& c : made_of)
      soup.texcoords.push_back(combine([&](HalfedgeId h) { return t[m.to_vertex(h)]; }, c));
  if (const auto col = m.get_vertex_property<Eigen::Vector3f>("v:color"))
    for (const auto& c : made_of) {
      const Vec3 rgb =
          combine([&](HalfedgeId h) { return Vec3(col[m.to_vertex(h)].cast<double>()); }, c);
      soup.colors.push_back(rgb.cast<float>());
    }
  return build_from_polygons(soup, m, {}, sharp);
}

}  // namespace

HalfedgeMesh subdivide_doo_sabin(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress) {
  require_faces(mesh, 0, "Doo-Sabin subdivision");
  if (params.crease_angle > 0)
    throw InputError(
        "Doo-Sabin subdivision has no crease rules: use crease_angle 0, or "
        "subdivide.catmull_clark for creases");
  if (!params.selection.empty())
    throw InputError(
        "Doo-Sabin subdivision makes a new face for every face, edge and vertex, so it cannot "
        "refine part of a mesh: clear the selection, or use subdivide.catmull_clark");
  return subdivide_levels(mesh, params, 4, progress, doo_sabin_level);
}

}  // namespace polylab
