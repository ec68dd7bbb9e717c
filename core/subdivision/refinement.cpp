#include "core/subdivision/refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "core/mesh/build.h"
#include "core/mesh/measures.h"

namespace polylab {

std::vector<uint8_t> sharp_edges(const HalfedgeMesh& mesh, double crease_angle) {
  std::vector<uint8_t> sharp(mesh.edges_size(), 0);
  std::vector<Vec3> normals;
  if (crease_angle > 0) {
    normals.assign(mesh.faces_size(), Vec3::Zero());
    for (FaceId f : mesh.faces()) normals[f.idx()] = face_normal(mesh, f);
  }
  const double cos_limit = std::cos(crease_angle * M_PI / 180.0);
  for (EdgeId e : mesh.edges()) {
    if (mesh.is_boundary(e)) {
      sharp[e.idx()] = 1;
    } else if (crease_angle > 0) {
      const Vec3& a = normals[mesh.face(e, 0).idx()];
      const Vec3& b = normals[mesh.face(e, 1).idx()];
      sharp[e.idx()] = a.dot(b) < cos_limit;
    }
  }
  return sharp;
}

Vec3 curve_point_beyond(const HalfedgeMesh& mesh, const std::vector<VertexClass>& classes,
                        VertexId v, VertexId other) {
  const VertexClass& c = classes[v.idx()];
  if (c.rule != VertexRule::Crease) return 2 * mesh.position(v) - mesh.position(other);
  return mesh.position(c.crease_ends[c.crease_ends[0] == other ? 1 : 0]);
}

Vec3 crease_vertex_point(const HalfedgeMesh& mesh, VertexId v, const VertexClass& c) {
  return 0.75 * mesh.position(v) +
         0.125 * (mesh.position(c.crease_ends[0]) + mesh.position(c.crease_ends[1]));
}

std::vector<VertexClass> classify_vertices(const HalfedgeMesh& mesh,
                                           const std::vector<uint8_t>& sharp,
                                           SubdivisionBoundary boundary) {
  std::vector<VertexClass> classes(mesh.vertices_size());
  for (VertexId v : mesh.vertices()) {
    if (mesh.is_isolated(v)) continue;
    VertexClass& c = classes[v.idx()];
    const bool on_boundary = mesh.is_boundary(v);
    if (on_boundary && boundary == SubdivisionBoundary::Fixed) {
      c.rule = VertexRule::Corner;
      continue;
    }
    int count = 0, valence = 0, first = -1, second = -1;
    for (HalfedgeId h : mesh.halfedges(v)) {
      if (sharp[mesh.edge(h).idx()]) {
        if (count < 2) c.crease_ends[count] = mesh.to_vertex(h);
        (count == 0 ? first : second) = valence;
        ++count;
      }
      ++valence;
    }
    c.rule = count == 0   ? VertexRule::Smooth
             : count == 1 ? VertexRule::Dart
             : count == 2 ? VertexRule::Crease
                          : VertexRule::Corner;
    // A boundary vertex of a single face is the corner of a sheet: it stays, as the corner of
    // the boundary curve (else the sheet's corners would round off).
    if (on_boundary && valence == 2) c.rule = VertexRule::Corner;
    if (c.rule == VertexRule::Crease) {
      // Regular: the crease cuts the one-ring of a regular vertex into two regular halves.
      const size_t faces = mesh.faces(v).size();
      c.regular_crease = on_boundary ? faces == 3 : valence == 6 && second - first == 3;
    }
  }
  return classes;
}

void require_faces(const HalfedgeMesh& mesh, size_t face_size, const char* scheme) {
  if (mesh.n_faces() == 0)
    throw InputError(std::string(scheme) + " subdivides meshes; this model has no faces");
  if (face_size == 0) return;
  for (FaceId f : mesh.faces())
    if (mesh.valence(f) != face_size)
      throw InputError(std::string(scheme) + " needs a mesh of triangles; face " +
                       std::to_string(f.idx()) + " has " + std::to_string(mesh.valence(f)) +
                       " sides: run mesh.triangulate first");
}

std::vector<uint8_t> selected_faces(const HalfedgeMesh& mesh,
                                    const std::vector<uint8_t>& selection) {
  std::vector<uint8_t> faces(mesh.faces_size(), 0);
  for (FaceId f : mesh.faces()) {
    bool all = true;
    for (VertexId v : mesh.vertices(f))
      all = all && v.idx() < selection.size() && selection[v.idx()];
    faces[f.idx()] = all;
  }
  return faces;
}

HalfedgeMesh subdivide_levels(const HalfedgeMesh& mesh, const SubdivisionParams& params,
                              double growth, Progress& progress, const SubdivisionLevel& level) {
  HalfedgeMesh current = mesh;
  // The faces to refine, as a property so that they survive the compaction below.
  const char* const kRefine = "f:subdivision_refine";
  if (!params.selection.empty()) {
    auto refine = current.add_face_property<uint8_t>(kRefine, 0);
    refine.vector() = selected_faces(current, params.selection);
    if (std::count(refine.vector().begin(), refine.vector().end(), 1) == 0)
      throw InputError(
          "the selection covers no whole face: select all the corners of the faces to refine");
  }
  // The refinement numbers elements by their index: compact the input first.
  if (current.has_garbage()) current.garbage_collection();
  LevelState state;
  state.sharp = sharp_edges(current, params.crease_angle);
  if (const auto refine = current.get_face_property<uint8_t>(kRefine)) {
    state.refine = refine.vector();
    current.remove_face_property(kRefine);
  }
  ProgressStages stages(progress);
  const double total = std::pow(growth, params.levels) - 1;
  for (int i = 0; i < params.levels; ++i) {
    stages((std::pow(growth, i) - 1) / total, (std::pow(growth, i + 1) - 1) / total);
    current = level(current, state, params, progress);
  }
  return current;
}

HalfedgeMesh build_from_polygons(const PolygonSoup& soup, const HalfedgeMesh& coarse,
                                 const std::vector<std::pair<uint32_t, uint32_t>>& sharp_pairs,
                                 std::vector<uint8_t>& sharp) {
  BuildParams build;
  build.policy = NonManifoldPolicy::Reject;
  HalfedgeMesh fine = build_mesh(soup, build).mesh;
  if (coarse.has_vertex_property("v:normal")) compute_vertex_normals(fine);
  sharp.assign(fine.edges_size(), 0);
  for (const auto& [a, b] : sharp_pairs) {
    const EdgeId e = fine.find_edge(VertexId(a), VertexId(b));
    if (e.is_valid()) sharp[e.idx()] = 1;
  }
  return fine;
}

Refinement::Refinement(const HalfedgeMesh& coarse, Split split)
    : coarse_(coarse),
      split_(split),
      n_vertices_(uint32_t(coarse.vertices_size())),
      n_edges_(uint32_t(coarse.edges_size())),
      n_faces_(uint32_t(coarse.faces_size())) {
  // Old vertices start where they are (isolated ones stay there).
  positions.assign(size(), Vec3::Zero());
  std::copy(coarse.positions().begin(), coarse.positions().end(), positions.begin());
}

namespace {

// A vertex attribute carried linearly: a vertex keeps its value, an edge point gets its ends'
// mean, a face point its face's mean.
template <class T>
std::vector<T> refine_vertex_attribute(const HalfedgeMesh& coarse, const VertexProperty<T>& p,
                                       const Refinement& r, bool face_points) {
  std::vector<T> out(r.size(), T::Zero());
  for (VertexId v : coarse.vertices()) out[r.vertex(v)] = p[v];
  for (EdgeId e : coarse.edges())
    out[r.edge_point(e)] = (p[coarse.vertex(e, 0)] + p[coarse.vertex(e, 1)]) / 2;
  if (face_points)
    for (FaceId f : coarse.faces()) {
      T sum = T::Zero();
      size_t n = 0;
      for (VertexId v : coarse.vertices(f)) sum += p[v], ++n;
      out[r.face_point(f)] = sum / float(n);
    }
  return out;
}

}  // namespace

HalfedgeMesh Refinement::build_uniform(std::vector<uint8_t>& sharp, Progress& progress) {
  const HalfedgeMesh& m = coarse_;
  const bool quads = split_ == Split::Quads;
  const uint32_t nv = n_vertices_, ne = n_edges_, nf = n_faces_;
  // Every coarse edge splits into two: edge e into 2e (from its first halfedge's tail to the
  // edge point) and 2e + 1. For a coarse halfedge h, `first` is the half from its tail to the
  // edge point, `second` the half from the edge point to its head.
  auto first = [](uint32_t h) { return (h & 1u) ? 2 * h + 1 : 2 * h; };
  auto second = [](uint32_t h) { return (h & 1u) ? 2 * h - 1 : 2 * h + 2; };
  // The edges inside the faces: three per triangle, or one per corner (edge point to face
  // point). `corner` numbers the faces' halfedges, face by face.
  std::vector<uint32_t> corner;
  uint32_t corners = 0;
  if (quads) {
    corner.assign(m.halfedges_size(), 0);
    for (FaceId f : m.faces())
      for (HalfedgeId h : m.halfedges(f)) corner[h.idx()] = corners++;
  }
  const uint32_t inner = quads ? corners : 3 * nf;
  const uint32_t fine_faces = quads ? corners : 4 * nf;

  HalfedgeMesh fine;
  fine.resize_for_build(size(), 2 * ne + inner, fine_faces);
  auto& hc = fine.halfedge_connectivity();
  auto& vc = fine.vertex_connectivity();
  auto& fc = fine.face_connectivity();
  auto link = [&](uint32_t a, uint32_t b) {
    hc[a].next = HalfedgeId(b);
    hc[b].prev = HalfedgeId(a);
  };
  auto cycle = [&](uint32_t face, std::initializer_list<uint32_t> loop) {
    const uint32_t* l = loop.begin();
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      hc[l[i]].face = FaceId(face);
      link(l[i], l[(i + 1) % n]);
    }
    fc[face].halfedge = HalfedgeId(l[0]);
  };

  // The halves of the coarse edges, with the boundary threaded through them.
  for (uint32_t h = 0; h < 2 * ne; ++h) {
    hc[first(h)].to_vertex = VertexId(nv + (h >> 1));
    hc[second(h)].to_vertex = m.to_vertex(HalfedgeId(h));
    if (m.is_boundary(HalfedgeId(h))) {
      hc[first(h)].face = hc[second(h)].face = FaceId();
      link(first(h), second(h));
      link(second(h), first(m.next(HalfedgeId(h)).idx()));
    }
  }
  for (VertexId v : m.vertices())
    if (!m.is_isolated(v)) vc[v.idx()].halfedge = HalfedgeId(first(m.halfedge(v).idx()));
  for (EdgeId e : m.edges()) {
    // The edge point's outgoing halfedge: the boundary one if the edge is on the boundary.
    const HalfedgeId h = m.is_boundary(m.halfedge(e, 1)) ? m.halfedge(e, 1) : m.halfedge(e, 0);
    vc[nv + e.idx()].halfedge = HalfedgeId(second(h.idx()));
  }
  progress.step(0.6, "refining the connectivity");

  const uint32_t inner_base = 2 * ne;  // edge index of the first inner edge
  if (!quads) {
    for (FaceId f : m.faces()) {
      const HalfedgeId h0 = m.halfedge(f), h1 = m.next(h0), h2 = m.next(h1);
      const uint32_t h[3] = {h0.idx(), h1.idx(), h2.idx()};
      // Inner edge i joins the edge points of h_i and h_{i+1}: its halfedge 2k runs
      // m_{i+1} -> m_i (in the corner triangle at the head of h_i), 2k + 1 back (centre).
      uint32_t a[3], b[3];
      for (int i = 0; i < 3; ++i) {
        const uint32_t k = inner_base + 3 * f.idx() + uint32_t(i);
        a[i] = 2 * k;
        b[i] = 2 * k + 1;
        hc[a[i]].to_vertex = VertexId(nv + (h[i] >> 1));
        hc[b[i]].to_vertex = VertexId(nv + (h[(i + 1) % 3] >> 1));
      }
      for (int i = 0; i < 3; ++i)
        cycle(4 * f.idx() + uint32_t(i), {first(h[(i + 1) % 3]), a[i], second(h[i])});
      cycle(4 * f.idx() + 3, {b[0], b[1], b[2]});
    }
  } else {
    for (FaceId f : m.faces()) {
      const uint32_t centre = nv + ne + f.idx();
      for (HalfedgeId h : m.halfedges(f)) {
        // Inner edge of corner h: 2k from h's edge point to the face point, 2k + 1 back.
        const uint32_t k = inner_base + corner[h.idx()];
        hc[2 * k].to_vertex = VertexId(centre);
        hc[2 * k + 1].to_vertex = VertexId(nv + (h.idx() >> 1));
      }
      vc[centre].halfedge = HalfedgeId(2 * (inner_base + corner[m.halfedge(f).idx()]) + 1);
      for (HalfedgeId h : m.halfedges(f)) {
        // The quad at h's head: to the next edge point, to the face point, back to this edge
        // point, back to the head.
        const uint32_t n = m.next(h).idx();
        cycle(corner[h.idx()], {first(n), 2 * (inner_base + corner[n]),
                                2 * (inner_base + corner[h.idx()]) + 1, second(h.idx())});
      }
    }
  }
  fine.positions() = std::move(positions);
  progress.step(0.8, "refining the attributes");

  if (const auto htex = m.get_halfedge_property<Vec2>("h:texcoord")) {
    // Per corner within its face (h:texcoord belongs to the corner at a halfedge's head), so
    // seams between charts stay where they were.
    auto fine_tex = fine.add_halfedge_property<Vec2>("h:texcoord", Vec2::Zero());
    auto mid = [&](HalfedgeId h) -> Vec2 { return (htex[m.prev(h)] + htex[h]) / 2; };
    for (FaceId f : m.faces()) {
      Vec2 sum = Vec2::Zero();
      double count = 0;
      for (HalfedgeId h : m.halfedges(f)) sum += htex[h], count += 1;
      for (HalfedgeId h : m.halfedges(f)) {
        const HalfedgeId n = m.next(h);
        fine_tex.vector()[first(n.idx())] = mid(n);
        fine_tex.vector()[second(h.idx())] = htex[h];
        if (quads) {
          fine_tex.vector()[2 * (inner_base + corner[n.idx()])] = sum / count;
          fine_tex.vector()[2 * (inner_base + corner[h.idx()]) + 1] = mid(h);
        }
      }
      if (!quads) {
        const HalfedgeId h[3] = {m.halfedge(f), m.next(m.halfedge(f)),
                                 m.next(m.next(m.halfedge(f)))};
        for (uint32_t i = 0; i < 3; ++i) {
          const uint32_t k = inner_base + 3 * f.idx() + i;
          fine_tex.vector()[2 * k] = mid(h[i]);
          fine_tex.vector()[2 * k + 1] = mid(h[(i + 1) % 3]);
        }
      }
    }
  }
  if (const auto p = m.get_vertex_property<Vec2>("v:texcoord"))
    fine.add_vertex_property<Vec2>("v:texcoord").vector() =
        refine_vertex_attribute(m, p, *this, quads);
  if (const auto p = m.get_vertex_property<Eigen::Vector3f>("v:color"))
    fine.add_vertex_property<Eigen::Vector3f>("v:color").vector() =
        refine_vertex_attribute(m, p, *this, quads);
  // Normals a file brought describe the coarse surface: the refined one gets its own.
  if (m.has_vertex_property("v:normal")) compute_vertex_normals(fine);

  std::vector<uint8_t> fine_sharp(fine.edges_size(), 0);
  for (uint32_t e = 0; e < ne; ++e) fine_sharp[2 * e] = fine_sharp[2 * e + 1] = sharp[e];
  sharp = std::move(fine_sharp);
  return fine;
}

std::vector<uint8_t> next_refinement(const PolygonSoup& soup, const HalfedgeMesh& fine,
                                     const std::vector<uint8_t>& piece,
                                     const std::vector<uint8_t>& rim, const char* scheme) {
  if (fine.faces_size() != soup.num_faces())
    throw Error(std::string(scheme) + ": the refined faces do not match the pieces made");
  std::vector<uint8_t> refine(fine.faces_size(), 0);
  for (size_t f = 0; f < soup.num_faces(); ++f) {
    bool inner = piece[f];
    for (uint32_t i = soup.face_offsets[f]; i < soup.face_offsets[f + 1]; ++i) {
      const uint32_t v = soup.face_vertices[i];
      inner = inner && !(v < rim.size() && rim[v]);
    }
    refine[f] = inner;
  }
  return refine;
}

HalfedgeMesh Refinement::build(LevelState& state, Progress& progress) {
  return state.refine.empty() ? build_uniform(state.sharp, progress)
                              : build_adaptive(state, progress);
}

HalfedgeMesh Refinement::build_adaptive(LevelState& state, Progress& progress) {
  const HalfedgeMesh& m = coarse_;
  const bool quads = split_ == Split::Quads;
  constexpr uint32_t kNone = UINT32_MAX;
  // Red faces split; their edges split. A triangle whose three edges all split is red too
  // (that adds no split edge, so the closure ends there).
  std::vector<uint8_t> red(state.refine), split(n_edges_, 0);
  for (FaceId f : m.faces())
    if (red[f.idx()])
      for (HalfedgeId h : m.halfedges(f)) split[m.edge(h).idx()] = 1;
  if (!quads)
    for (FaceId f : m.faces()) {
      bool all = true;
      for (HalfedgeId h : m.halfedges(f)) all = all && split[m.edge(h).idx()];
      red[f.idx()] = red[f.idx()] || all;
    }
  // Inside: every face around is red. Only there do the scheme's rules apply; elsewhere old
  // vertices stay and edge points are midpoints, so the faces that do not split keep their
  // shape and the transition faces lie in them.
  auto all_red = [&](auto halfedges) {
    for (HalfedgeId h : halfedges)
      if (m.face(h).is_valid() && !red[m.face(h).idx()]) return false;
    return true;
  };
  std::vector<uint8_t> inside_vertex(n_vertices_, 0), inside_edge(n_edges_, 0);
  for (VertexId v : m.vertices())
    if (!m.is_isolated(v)) inside_vertex[v.idx()] = all_red(m.halfedges(v));
  for (EdgeId e : m.edges())
    inside_edge[e.idx()] =
        split[e.idx()] && all_red(std::array<HalfedgeId, 2>{m.halfedge(e, 0), m.halfedge(e, 1)});

  // The refined vertices that exist: all old ones, the points of split edges, the face points
  // of red faces (quads); `rim` marks those on the border of the red region.
  std::vector<uint32_t> index(size(), kNone);
  PolygonSoup soup;
  std::vector<uint8_t> rim;
  auto add = [&](uint32_t x, const Vec3& p, bool on_rim) {
    index[x] = uint32_t(soup.positions.size());
    soup.positions.push_back(p);
    rim.push_back(on_rim);
  };
  for (VertexId v : m.vertices())
    add(vertex(v), inside_vertex[v.idx()] ? positions[vertex(v)] : m.position(v),
        !inside_vertex[v.idx()]);
  for (EdgeId e : m.edges())
    if (split[e.idx()])
      add(edge_point(e),
          inside_edge[e.idx()]
              ? positions[edge_point(e)]
              : Vec3((m.position(m.vertex(e, 0)) + m.position(m.vertex(e, 1))) / 2),
          !inside_edge[e.idx()]);
  if (quads)
    for (FaceId f : m.faces())
      if (red[f.idx()]) add(face_point(f), positions[face_point(f)], false);
  progress.step(0.5, "refining the selected faces");

  // Face by face: its ring of corners and split edges' points in order, each with its UV in the
  // face's chart; then the pieces.
  const auto htex = m.get_halfedge_property<Vec2>("h:texcoord");
  struct Point {
    uint32_t vertex;
    Vec2 uv;
    bool corner;
  };
  std::vector<Point> ring;
  std::vector<uint8_t> child;  // per refined face: a piece of a red face
  auto emit = [&](std::initializer_list<Point> pts, bool of_red) {
    for (const Point& q : pts) {
      soup.face_vertices.push_back(q.vertex);
      if (htex) soup.corner_texcoords.push_back(q.uv);
    }
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
    child.push_back(of_red);
  };
  for (FaceId f : m.faces()) {
    ring.clear();
    Vec2 uv_sum = Vec2::Zero();
    double n = 0;
    for (HalfedgeId h : m.halfedges(f)) {
      const Vec2 at_tail = htex ? htex[m.prev(h)] : Vec2::Zero();
      const Vec2 at_head = htex ? htex[h] : Vec2::Zero();
      ring.push_back({index[vertex(m.from_vertex(h))], at_tail, true});
      if (split[m.edge(h).idx()])
        ring.push_back({index[edge_point(m.edge(h))], Vec2((at_tail + at_head) / 2), false});
      uv_sum += at_tail, n += 1;
    }
    const size_t k = ring.size();
    auto at = [&](size_t i) -> const Point& { return ring[i % k]; };
    if (red[f.idx()] && quads) {
      // n quads around the face point: previous edge point, corner, next edge point, centre.
      const Point centre{index[face_point(f)], uv_sum / n, false};
      for (size_t i = 0; i < k; i += 2) emit({at(i + k - 1), at(i), at(i + 1), centre}, true);
    } else if (red[f.idx()]) {
      for (size_t i = 0; i < k; i += 2) emit({at(i + k - 1), at(i), at(i + 1)}, true);
      emit({at(1), at(3), at(5)}, true);
    } else if (quads || k == 3) {
      // A polygon keeps its shape, its split edges' points as extra corners.
      for (size_t i = 0; i < k; ++i) {
        soup.face_vertices.push_back(ring[i].vertex);
        if (htex) soup.corner_texcoords.push_back(ring[i].uv);
      }
      soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
      child.push_back(0);
    } else if (k == 4) {
      // Green: cut from the split edge's point to the opposite corner.
      size_t i = 0;
      while (ring[i].corner) ++i;
      emit({at(i + 3), at(i), at(i + 2)}, false);
      emit({at(i), at(i + 1), at(i + 2)}, false);
    } else {
      // Two split edges (x y m1 z m2, x -> y whole): the corner z's triangle, and the rest
      // cut from x.
      size_t x = 0;
      while (!(ring[x].corner && at(x + 1).corner)) ++x;
      emit({at(x + 2), at(x + 3), at(x + 4)}, false);
      emit({at(x), at(x + 1), at(x + 2)}, false);
      emit({at(x), at(x + 2), at(x + 4)}, false);
    }
  }
  // Vertex attributes, linearly, as in the uniform build.
  auto carry = [&](auto& out, const auto& p) {
    const auto all = refine_vertex_attribute(m, p, *this, quads);
    using T = typename std::decay_t<decltype(all)>::value_type;
    out.assign(soup.positions.size(), T::Zero());
    for (size_t x = 0; x < all.size(); ++x)
      if (index[x] != kNone) out[index[x]] = all[x];
  };
  if (const auto t = m.get_vertex_property<Vec2>("v:texcoord")) carry(soup.texcoords, t);
  if (const auto c = m.get_vertex_property<Eigen::Vector3f>("v:color")) carry(soup.colors, c);
  std::vector<std::pair<uint32_t, uint32_t>> sharp_pairs;
  for (EdgeId e : m.edges()) {
    if (!state.sharp[e.idx()]) continue;
    const uint32_t a = index[vertex(m.vertex(e, 0))], b = index[vertex(m.vertex(e, 1))];
    if (split[e.idx()]) {
      sharp_pairs.emplace_back(a, index[edge_point(e)]);
      sharp_pairs.emplace_back(index[edge_point(e)], b);
    } else {
      sharp_pairs.emplace_back(a, b);
    }
  }
  progress.step(0.8, "assembling the refined mesh");
  HalfedgeMesh fine = build_from_polygons(soup, m, sharp_pairs, state.sharp);
  state.refine = next_refinement(soup, fine, child, rim, "adaptive subdivision");
  return fine;
}

}  // namespace polylab
