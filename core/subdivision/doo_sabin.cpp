#include "core/subdivision/doo_sabin.h"

#include <algorithm>
#include <cmath>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"

namespace polylab {

namespace {

HalfedgeMesh doo_sabin_level(const HalfedgeMesh& m, LevelState& state,
                             const SubdivisionParams& params, Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  PolygonSoup soup;
  std::vector<std::pair<uint32_t, uint32_t>> sharp_pairs;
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
  // Adaptive: only the faces to refine make new faces. The rim between them and the rest is
  // cut like a sharp edge whose ends are corners: the refined side reaches its vertices and
  // midpoints, which the faces outside take as extra corners (so the mesh stays conforming).
  auto refined = [&](FaceId f) {
    return f.is_valid() && (state.refine.empty() || state.refine[f.idx()]);
  };
  auto rim = [&](EdgeId e) {
    const FaceId f = m.face(e, 0), g = m.face(e, 1);
    return f.is_valid() && g.is_valid() && refined(f) != refined(g);
  };
  auto cut = [&](EdgeId e) { return sharp[e.idx()] || rim(e); };
  std::vector<uint8_t> touches_refined(m.vertices_size(), 0), touches_other(m.vertices_size(), 0);
  for (FaceId f : m.faces())
    for (VertexId v : m.vertices(f)) (refined(f) ? touches_refined : touches_other)[v.idx()] = 1;
  std::vector<uint32_t> corner(m.halfedges_size(), 0);
  for (FaceId f : m.faces()) {
    if (!refined(f)) continue;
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
  // Sharp edges (the boundary, and creases) cut the surface: each side refines up to the
  // edge's Chaikin curve, which both sides share. Corners (three or more sharp edges, a boundary
  // vertex of one face, every boundary vertex when fixed, and what were corners before) stay.
  std::vector<VertexClass> classes = classify_vertices(m, sharp, params.boundary);
  for (VertexId v : m.vertices())
    if (v.idx() < state.corners.size() && state.corners[v.idx()] && !m.is_isolated(v))
      classes[v.idx()].rule = VertexRule::Corner;
  // Vertices on the rim or outside stay too.
  auto is_corner = [&](VertexId v) {
    return classes[v.idx()].rule == VertexRule::Corner || touches_other[v.idx()];
  };
  std::vector<uint32_t> kept(m.vertices_size(), kNone);
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v) || !is_corner(v)) continue;
    HalfedgeId in = m.opposite(m.halfedge(v));  // a halfedge into v inside a face
    if (m.is_boundary(in)) in = m.prev(m.halfedge(v));
    kept[v.idx()] = add({{in, 1.0}});
  }
  // The curve points of every sharp edge by its halfedges, from tail to head: Chaikin's 3/4 and
  // 1/4, a corner end's own point instead of the point next to it, and the midpoint between two
  // corners (so a fixed boundary's edges are halved). Both halfedges of an edge share them.
  std::vector<std::vector<uint32_t>> curve(m.halfedges_size());
  std::vector<uint8_t> on_rim;  // per new point: on the rim of the refined region
  for (EdgeId e : m.edges()) {
    if (!cut(e) || !(refined(m.face(e, 0)) || refined(m.face(e, 1)))) continue;
    HalfedgeId h = m.halfedge(e, 0);
    if (!refined(m.face(h))) h = m.opposite(h);  // h lies in a refined face: its corners weigh
    const VertexId a = m.from_vertex(h), b = m.to_vertex(h);
    const HalfedgeId at_a = m.prev(h), at_b = h;
    std::vector<uint32_t>& pts = curve[h.idx()];
    if (is_corner(a) && is_corner(b)) {
      pts = {kept[a.idx()], add({{at_a, 0.5}, {at_b, 0.5}}), kept[b.idx()]};
    } else {
      pts.push_back(is_corner(a) ? kept[a.idx()] : add({{at_a, 0.75}, {at_b, 0.25}}));
      pts.push_back(is_corner(b) ? kept[b.idx()] : add({{at_a, 0.25}, {at_b, 0.75}}));
    }
    curve[m.opposite(h).idx()].assign(pts.rbegin(), pts.rend());
    if (rim(e)) {
      on_rim.resize(soup.positions.size(), 0);
      for (uint32_t x : pts) on_rim[x] = 1;
    } else {
      for (size_t i = 0; i + 1 < pts.size(); ++i) sharp_pairs.emplace_back(pts[i], pts[i + 1]);
    }
  }
  on_rim.resize(soup.positions.size(), 0);
  for (VertexId v : m.vertices())
    if (kept[v.idx()] != kNone && touches_other[v.idx()]) on_rim[kept[v.idx()]] = 1;
  progress.step(0.3, "corner points");

  std::vector<uint32_t> face;
  std::vector<uint8_t> piece;  // per new face: made by refining (not a face left outside)
  auto emit = [&](bool refining = true) {
    soup.add_face(face.begin(), face.end());
    piece.push_back(refining);
    face.clear();
  };
  // F-faces: the corner points of every face, in its order. A face outside stays, with the rim
  // midpoints of its edges as extra corners.
  for (FaceId f : m.faces()) {
    if (refined(f)) {
      for (HalfedgeId h : m.halfedges(f)) face.push_back(corner[h.idx()]);
      emit();
      continue;
    }
    for (HalfedgeId h : m.halfedges(f)) {
      face.push_back(kept[m.from_vertex(h).idx()]);
      if (rim(m.edge(h))) face.push_back(curve[h.idx()][1]);
    }
    emit(false);
  }
  // E-faces: across every smooth edge a -> b (face f on the left, g on the right):
  // (g's corner at a, g's at b, f's at b, f's at a). On each side of a sharp edge, the side's
  // strip up to the curve: (f's at b, f's at a, the curve from a to b).
  for (EdgeId e : m.edges()) {
    for (const HalfedgeId h : {m.halfedge(e, 0), m.halfedge(e, 1)}) {
      if (!refined(m.face(h))) continue;
      const HalfedgeId o = m.opposite(h);
      const uint32_t f_at_a = corner[m.prev(h).idx()], f_at_b = corner[h.idx()];
      if (cut(e)) {
        face = {f_at_b, f_at_a};
        face.insert(face.end(), curve[h.idx()].begin(), curve[h.idx()].end());
        emit();
      } else if (h == m.halfedge(e, 0)) {
        face = {corner[o.idx()], corner[m.prev(o).idx()], f_at_b, f_at_a};
        emit();
      }
    }
  }
  // V-faces: the corner points around every vertex, counter-clockwise (face(h) lies between
  // the outgoing halfedges h and ccw(h)); sharp edges cut the ring into sectors, each closed by
  // the curve points next to the vertex (the vertex's own point at a corner). A corner's sector
  // of one face needs no face: its two strips meet there.
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v) || !touches_refined[v.idx()]) continue;
    std::vector<HalfedgeId> ring;
    for (HalfedgeId h : m.halfedges(v)) ring.push_back(h);
    // Start at a sharp edge, if any.
    size_t first = 0;
    while (first < ring.size() && !cut(m.edge(ring[first]))) ++first;
    if (first == ring.size()) {
      for (HalfedgeId h : ring) face.push_back(corner[m.prev(h).idx()]);
      emit();
      continue;
    }
    std::rotate(ring.begin(), ring.begin() + long(first), ring.end());
    for (size_t s = 0; s < ring.size();) {
      size_t t = s + 1;
      while (t < ring.size() && !cut(m.edge(ring[t]))) ++t;
      // The sector of faces face(ring[s]) .. face(ring[t - 1]), from edge s to edge t: the hole
      // at a boundary, or faces outside, need none.
      if (refined(m.face(ring[s]))) {
        const uint32_t from = curve[ring[s].idx()].front();
        const uint32_t to = curve[ring[t % ring.size()].idx()].front();
        face.push_back(from);
        for (size_t i = s; i < t; ++i) face.push_back(corner[m.prev(ring[i]).idx()]);
        if (to != from) {
          face.push_back(to);
          if (t - s > 1 || ring.size() > 1) sharp_pairs.emplace_back(to, from);
        }
        if (face.size() >= 3) emit();
        face.clear();
      }
      s = t;
    }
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
  HalfedgeMesh fine = build_from_polygons(soup, m, sharp_pairs, sharp);
  if (!state.refine.empty()) {
    state.refine = next_refinement(soup, fine, piece, on_rim, "Doo-Sabin subdivision");
  }
  // Boundary edges are sharp whatever made them; corners stay corners.
  for (EdgeId e : fine.edges())
    if (fine.is_boundary(e)) sharp[e.idx()] = 1;
  state.corners.assign(fine.vertices_size(), 0);
  for (VertexId v : m.vertices())
    if (kept[v.idx()] != kNone) state.corners[kept[v.idx()]] = 1;
  return fine;
}

}  // namespace

HalfedgeMesh subdivide_doo_sabin(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                                 Progress& progress) {
  require_faces(mesh, 0, "Doo-Sabin subdivision");
  return subdivide_levels(mesh, params, 4, progress, doo_sabin_level);
}

}  // namespace polylab
