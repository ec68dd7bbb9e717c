#include "core/subdivision/sqrt3.h"

#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"

namespace polylab {

namespace {

HalfedgeMesh sqrt3_level(const HalfedgeMesh& m, LevelState& state, const SubdivisionParams& params,
                         bool trisect, Progress& progress) {
  std::vector<uint8_t>& sharp = state.sharp;
  // Adaptive (Kobbelt 2000, sec. 4): only the faces to refine split, and since sqrt(3) splits
  // no edge, no closure is needed: an old edge between a split and a whole face is not flipped.
  auto refined = [&](FaceId f) {
    return f.is_valid() && (state.refine.empty() || state.refine[f.idx()]);
  };
  auto inside = [&](auto halfedges) {
    for (HalfedgeId h : halfedges)
      if (m.face(h).is_valid() && !refined(m.face(h))) return false;
    return true;
  };
  const std::vector<VertexClass> classes = classify_vertices(m, sharp, params.boundary);
  const bool fixed = params.boundary == SubdivisionBoundary::Fixed;
  PolygonSoup soup;
  soup.positions = m.positions();
  // Old vertices: relaxed towards the ring (alpha_n = (4 - 2 cos(2 pi / n)) / 9); on a sharp
  // curve, the ternary B-spline mask on the levels that trisect it; corners stay.
  std::vector<uint8_t> rim(m.vertices_size(), 0);  // old vertices that do not all refine
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    if (!inside(m.halfedges(v))) {
      rim[v.idx()] = 1;
      continue;
    }
    const VertexClass& c = classes[v.idx()];
    const Vec3& p = m.position(v);
    if (c.rule == VertexRule::Smooth || c.rule == VertexRule::Dart) {
      Vec3 ring = Vec3::Zero();
      double n = 0;
      for (VertexId w : m.vertices(v)) ring += m.position(w), n += 1;
      const double alpha = (4 - 2 * std::cos(2 * M_PI / n)) / 9;
      soup.positions[v.idx()] = (1 - alpha) * p + (alpha / n) * ring;
    } else if (c.rule == VertexRule::Crease && trisect && !(fixed && m.is_boundary(v))) {
      soup.positions[v.idx()] =
          (19 * p + 4 * (m.position(c.crease_ends[0]) + m.position(c.crease_ends[1]))) / 27;
    }
  }
  // Centroids of the faces. What each new vertex stands on (its face, or its edge and which
  // third) carries the attributes along.
  struct Origin {
    FaceId face;
    EdgeId edge;
    bool near_a = false;
  };
  std::vector<Origin> origin(m.vertices_size());
  std::vector<uint32_t> centre(m.faces_size(), kNone);
  for (FaceId f : m.faces()) {
    if (!refined(f)) continue;
    centre[f.idx()] = uint32_t(soup.positions.size());
    soup.positions.push_back(face_centroid(m, f));
    origin.push_back({f, EdgeId(), false});
  }
  // On trisecting levels, two points on every sharp edge: near its first halfedge's tail and
  // near its head. The curve continues beyond an end that is a crease vertex; elsewhere it ends
  // (mirrored).
  std::vector<std::pair<uint32_t, uint32_t>> thirds(m.edges_size(), {kNone, kNone});
  if (trisect)
    for (EdgeId e : m.edges()) {
      if (!sharp[e.idx()] || !inside(std::array<HalfedgeId, 2>{m.halfedge(e, 0), m.halfedge(e, 1)}))
        continue;
      const VertexId a = m.vertex(e, 1), b = m.vertex(e, 0);  // halfedge(e, 0) runs a -> b
      const Vec3 &pa = m.position(a), &pb = m.position(b);
      auto beyond = [&](VertexId v, VertexId other) {
        return curve_point_beyond(m, classes, v, other);
      };
      const bool linear = fixed && m.is_boundary(e);
      const Vec3 near_a =
          linear ? Vec3((2 * pa + pb) / 3) : Vec3((beyond(a, b) + 16 * pa + 10 * pb) / 27);
      const Vec3 near_b =
          linear ? Vec3((pa + 2 * pb) / 3) : Vec3((10 * pa + 16 * pb + beyond(b, a)) / 27);
      thirds[e.idx()] = {uint32_t(soup.positions.size()), uint32_t(soup.positions.size() + 1)};
      soup.positions.push_back(near_a);
      soup.positions.push_back(near_b);
      origin.push_back({FaceId(), e, true});
      origin.push_back({FaceId(), e, false});
    }
  progress.step(0.3, "new points");

  // The third vertex each face offers an old smooth edge for its flip: the face's centroid, or,
  // in a face split along a trisected sharp edge, the trisection point next to that edge.
  std::vector<uint32_t> third(m.halfedges_size(), kNone);
  std::vector<std::pair<uint32_t, uint32_t>> new_sharp;
  // UVs per corner, each in the chart of the face it comes from.
  const auto htex = m.get_halfedge_property<Vec2>("h:texcoord");
  auto corner_uv = [&](VertexId v, FaceId f) -> Vec2 {
    for (HalfedgeId h : m.halfedges(f))
      if (m.to_vertex(h) == v) return htex[h];
    return Vec2::Zero();
  };
  auto uv_of = [&](uint32_t x, FaceId chart) -> Vec2 {
    if (x < m.vertices_size()) return corner_uv(VertexId(x), chart);
    const Origin& o = origin[x];
    if (o.face.is_valid()) {
      Vec2 sum = Vec2::Zero();
      double n = 0;
      for (HalfedgeId h : m.halfedges(o.face)) sum += htex[h], n += 1;
      return sum / n;
    }
    const Vec2 a = corner_uv(m.vertex(o.edge, 1), chart), b = corner_uv(m.vertex(o.edge, 0), chart);
    return o.near_a ? Vec2((2 * a + b) / 3) : Vec2((a + 2 * b) / 3);
  };
  std::vector<uint8_t> piece;  // per new face: 1 if it is a piece of refined faces
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c, FaceId fa, FaceId fb, FaceId fc) {
    soup.add_face({a, b, c});
    piece.push_back(refined(fa) || refined(fb) || refined(fc));
    if (!htex) return;
    soup.corner_texcoords.push_back(uv_of(a, fa));
    soup.corner_texcoords.push_back(uv_of(b, fb));
    soup.corner_texcoords.push_back(uv_of(c, fc));
  };
  // The points along the halfedge h of its face: its tail, then the trisection points if any.
  auto along = [&](HalfedgeId h, std::vector<uint32_t>& out) {
    out.push_back(m.from_vertex(h).idx());
    const auto& t = thirds[m.edge(h).idx()];
    if (t.first == kNone) return;
    const bool forward = (h.idx() & 1u) == 0;  // halfedge(e, 0): tail a, near_a first
    out.push_back(forward ? t.first : t.second);
    out.push_back(forward ? t.second : t.first);
  };
  for (FaceId f : m.faces()) {
    if (!refined(f)) {
      const HalfedgeId h = m.halfedge(f);
      tri(m.from_vertex(h).idx(), m.to_vertex(h).idx(), m.to_vertex(m.next(h)).idx(), f, f, f);
      continue;
    }
    const uint32_t c = centre[f.idx()];
    size_t cut = 0;
    HalfedgeId cut_h;
    for (HalfedgeId h : m.halfedges(f))
      if (thirds[m.edge(h).idx()].first != kNone) ++cut, cut_h = h;
    if (cut == 1) {
      // Kobbelt's boundary split: (P2, pl, P5), (pl, pr, P5), (pr, P3, P5) for the sharp edge
      // P2 -> P3 and the apex P5; the outer two hand their smooth edges to the flips.
      std::vector<uint32_t> pts;
      along(cut_h, pts);
      const uint32_t apex = m.to_vertex(m.next(cut_h)).idx();
      tri(pts[1], pts[2], apex, f, f, f);
      third[m.next(cut_h).idx()] = pts[2];
      third[m.prev(cut_h).idx()] = pts[1];
      continue;
    }
    // Otherwise a fan around the centroid over the face's boundary points; the pieces on
    // sharp edges stay, those on smooth edges are flipped.
    for (HalfedgeId h : m.halfedges(f)) {
      if (!sharp[m.edge(h).idx()]) {
        third[h.idx()] = c;
        continue;
      }
      std::vector<uint32_t> pts;
      along(h, pts);
      pts.push_back(m.to_vertex(h).idx());
      for (size_t i = 0; i + 1 < pts.size(); ++i) tri(pts[i], pts[i + 1], c, f, f, f);
    }
  }
  // Sharp edges: kept whole, or in three pieces.
  for (EdgeId e : m.edges()) {
    if (!sharp[e.idx()]) continue;
    const uint32_t a = m.vertex(e, 1).idx(), b = m.vertex(e, 0).idx();
    const auto& t = thirds[e.idx()];
    if (t.first == kNone) {
      new_sharp.emplace_back(a, b);
    } else {
      new_sharp.emplace_back(a, t.first);
      new_sharp.emplace_back(t.first, t.second);
      new_sharp.emplace_back(t.second, b);
    }
  }
  // The flips: the smooth edge a -> b between faces f (left) and g (right) becomes the edge
  // between their third vertices.
  for (EdgeId e : m.edges()) {
    if (sharp[e.idx()]) continue;
    const HalfedgeId h = m.halfedge(e, 0), o = m.opposite(h);
    const uint32_t a = m.from_vertex(h).idx(), b = m.to_vertex(h).idx();
    const FaceId f = m.face(h), g = m.face(o);
    if (refined(f) && refined(g)) {
      tri(a, third[o.idx()], third[h.idx()], f, g, f);
      tri(b, third[h.idx()], third[o.idx()], f, f, g);
    } else if (refined(f)) {
      tri(a, b, third[h.idx()], f, f, f);  // not flipped: g stays whole
    } else if (refined(g)) {
      tri(b, a, third[o.idx()], g, g, g);
    }
  }
  progress.step(0.6, "flipping the old edges");

  // Vertex attributes, linearly: old vertices keep theirs, centroids average their face's,
  // trisection points interpolate their edge's.
  auto carry = [&](auto& out, const auto& p) {
    using T = std::decay_t<decltype(p[VertexId(0)])>;
    out.assign(soup.positions.size(), T::Zero());
    for (VertexId v : m.vertices()) out[v.idx()] = p[v];
    for (size_t x = m.vertices_size(); x < soup.positions.size(); ++x) {
      const Origin& o = origin[x];
      if (o.face.is_valid()) {
        T sum = T::Zero();
        float n = 0;
        for (VertexId v : m.vertices(o.face)) sum += p[v], n += 1;
        out[x] = sum / n;
      } else {
        const T a = p[m.vertex(o.edge, 1)], b = p[m.vertex(o.edge, 0)];
        out[x] = o.near_a ? T((2 * a + b) / 3) : T((a + 2 * b) / 3);
      }
    }
  };
  if (const auto t = m.get_vertex_property<Vec2>("v:texcoord")) carry(soup.texcoords, t);
  if (const auto c = m.get_vertex_property<Eigen::Vector3f>("v:color")) carry(soup.colors, c);

  HalfedgeMesh fine = build_from_polygons(soup, m, new_sharp, sharp);
  if (!state.refine.empty()) {
    state.refine = next_refinement(soup, fine, piece, rim, "sqrt(3) subdivision");
  }
  return fine;
}

}  // namespace

HalfedgeMesh subdivide_sqrt3(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                             Progress& progress) {
  require_faces(mesh, 3, "sqrt(3) subdivision");
  int level = 0;
  return subdivide_levels(mesh, params, 3, progress,
                          [&level](const HalfedgeMesh& m, LevelState& state,
                                   const SubdivisionParams& p, Progress& progress) {
                            // Sharp curves are trisected on every second level.
                            return sqrt3_level(m, state, p, ++level % 2 == 0, progress);
                          });
}

}  // namespace polylab
