#include "core/mesh/build.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "core/error.h"
#include "core/parallel/parallel_for.h"

namespace polylab {

namespace {

void check_soup(const PolygonSoup& soup) {
  const size_t nv = soup.positions.size();
  if (soup.face_offsets.empty() || soup.face_offsets.front() != 0)
    throw InputError("face offsets must start at 0");
  if (soup.face_offsets.back() != soup.face_vertices.size())
    throw InputError("face offsets end at " + std::to_string(soup.face_offsets.back()) +
                     " but there are " + std::to_string(soup.face_vertices.size()) +
                     " face vertex indices");
  serial_chunks(soup.face_offsets.size() - 1, kSerialChunk, [&](size_t begin, size_t end) {
    for (size_t f = begin; f < end; ++f) {
      // Offsets that run past the indices, or back (a snapshot's are the file's), are refused
      // before any index is read; in 64 bits, so that an offset near 2^32 cannot wrap.
      if (soup.face_offsets[f + 1] > soup.face_vertices.size())
        throw InputError("face " + std::to_string(f) + " ends at index " +
                         std::to_string(soup.face_offsets[f + 1]) + " but there are " +
                         std::to_string(soup.face_vertices.size()) + " face vertex indices");
      if (uint64_t(soup.face_offsets[f + 1]) < uint64_t(soup.face_offsets[f]) + 3)
        throw InputError(
            "face " + std::to_string(f) + " has " +
            std::to_string(int64_t(soup.face_offsets[f + 1]) - int64_t(soup.face_offsets[f])) +
            " vertices; a face needs at least 3");
      for (uint32_t c = soup.face_offsets[f]; c < soup.face_offsets[f + 1]; ++c)
        if (soup.face_vertices[c] >= nv)
          throw InputError("face " + std::to_string(f) + " uses vertex " +
                           std::to_string(soup.face_vertices[c]) + " but there are only " +
                           std::to_string(nv) + " vertices");
    }
  });
  auto check_size = [](size_t got, size_t want, const std::string& what) {
    if (got != 0 && got != want)
      throw InputError(what + " has " + std::to_string(got) + " entries, expected " +
                       std::to_string(want));
  };
  check_size(soup.normals.size(), nv, "the normal array");
  check_size(soup.colors.size(), nv, "the colour array");
  check_size(soup.texcoords.size(), nv, "the texture coordinate array");
  check_size(soup.corner_texcoords.size(), soup.face_vertices.size(),
             "the per-corner texture coordinate array");
  for (const auto& s : soup.vertex_scalars)
    if (s.values.size() != nv)
      throw InputError("vertex field '" + s.name + "' has " + std::to_string(s.values.size()) +
                       " values, expected " + std::to_string(nv));
  for (const auto& s : soup.face_scalars)
    if (s.values.size() != soup.num_faces())
      throw InputError("face field '" + s.name + "' has " + std::to_string(s.values.size()) +
                       " values, expected " + std::to_string(soup.num_faces()));
}

bool uses_a_vertex_twice(const uint32_t* v, size_t n) {
  if (n == 3) return v[0] == v[1] || v[1] == v[2] || v[0] == v[2];  // nearly every face
  if (n <= 16) {
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j)
        if (v[i] == v[j]) return true;
    return false;
  }
  std::vector<uint32_t> sorted(v, v + n);
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

}  // namespace

// The long loops here run in order through serial_chunks, which lets a cold run in
// WebAssembly leave baseline code after the first chunks.
BuildResult build_mesh(const PolygonSoup& soup, const BuildParams& params) {
  check_soup(soup);
  const bool reject = params.policy == NonManifoldPolicy::Reject;
  const uint32_t nv_in = uint32_t(soup.positions.size());
  BuildResult result;
  BuildReport& report = result.report;
  report.warnings = soup.warnings;

  // 1. Keep the faces that use each vertex once. Corner arrays cover kept faces only.
  // Corners are numbered in 31 bits: the pairing below packs one with a direction bit.
  if (soup.face_vertices.size() >= (size_t(1) << 31))
    throw InputError("the mesh has more than 2^31 face corners; split it into parts");
  std::vector<uint32_t>& kept_faces = result.face_origin;
  std::vector<uint32_t> offsets(soup.num_faces() + 1, 0);  // per kept face
  // Corner -> vertex, in the input's numbering until the fans split it.
  std::vector<uint32_t> cv(soup.face_vertices.size());
  std::vector<uint32_t> corner_src;  // corner -> index in soup.face_vertices, for corner UVs
  const bool corner_uvs = !soup.corner_texcoords.empty();
  if (corner_uvs) corner_src.resize(soup.face_vertices.size());
  kept_faces.resize(soup.num_faces());
  // Written in place rather than pushed: this loop runs once per face of every mesh built.
  uint32_t nf = 0, nc = 0;
  bool triangles = true;
  serial_chunks(soup.num_faces(), kSerialChunk, [&](size_t begin, size_t end) {
    for (uint32_t f = uint32_t(begin); f < end; ++f) {
      const uint32_t b = soup.face_offsets[f], e = soup.face_offsets[f + 1];
      const uint32_t* v = &soup.face_vertices[b];
      if (uses_a_vertex_twice(v, e - b)) {
        if (reject)
          throw InputError("face " + std::to_string(f) +
                           " uses the same vertex twice (a degenerate face)");
        ++report.degenerate_faces;
        report.dropped_faces.push_back(f);
        continue;
      }
      triangles = triangles && e - b == 3;
      kept_faces[nf++] = f;
      for (uint32_t c = b; c < e; ++c, ++nc) {
        cv[nc] = soup.face_vertices[c];
        if (corner_uvs) corner_src[nc] = c;
      }
      offsets[nf] = nc;
    }
  });
  kept_faces.resize(nf);
  offsets.resize(nf + 1);
  cv.resize(nc);
  // Successor and predecessor of a corner within its face: arithmetic when every face is a
  // triangle (the common case, and the arrays' memory traffic is much of the cost), else
  // tabled once.
  std::vector<uint32_t> next_of, prev_of;
  if (!triangles) {
    next_of.resize(nc);
    prev_of.resize(nc);
    for (uint32_t f = 0; f < nf; ++f) {
      const uint32_t b = offsets[f], e = offsets[f + 1];
      for (uint32_t c = b; c < e; ++c) {
        next_of[c] = c + 1 == e ? b : c + 1;
        prev_of[c] = c == b ? e - 1 : c - 1;
      }
    }
  }
  auto next_corner = [&](uint32_t c) {
    return triangles ? (c % 3 == 2 ? c - 2 : c + 1) : next_of[c];
  };
  auto prev_corner = [&](uint32_t c) {
    return triangles ? (c % 3 == 0 ? c + 2 : c - 1) : prev_of[c];
  };
  auto input_face_of = [&](uint32_t c) {  // for messages
    return kept_faces[size_t(std::upper_bound(offsets.begin(), offsets.end(), c) -
                             offsets.begin()) -
                      1];
  };

  // 2. Pair corner edges (corner c's edge runs from cv[c] to cv[next(c)]) into manifold edges.
  // Buckets by lower endpoint, then grouped by the upper one: O(corners).
  std::vector<uint32_t> mate(nc, kNone);
  {
    std::vector<uint32_t> bucket_start(nv_in + 1, 0);
    serial_chunks(nc, kSerialChunk, [&](size_t begin, size_t end) {
      for (uint32_t c = uint32_t(begin); c < end; ++c)
        ++bucket_start[std::min(cv[c], cv[next_corner(c)]) + 1];
    });
    for (uint32_t v = 0; v < nv_in; ++v) bucket_start[v + 1] += bucket_start[v];
    std::vector<uint32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
    // Each entry packs (upper endpoint, corner, whether the corner runs from the lower
    // endpoint) so that a plain integer sort groups the edges, uses in corner order, and the
    // groups read no other array.
    std::vector<uint64_t> keyed(nc);
    serial_chunks(nc, kSerialChunk, [&](size_t begin, size_t end) {
      for (uint32_t c = uint32_t(begin); c < end; ++c) {
        const uint32_t a = cv[c], b = cv[next_corner(c)];
        keyed[fill[std::min(a, b)]++] =
            (uint64_t(std::max(a, b)) << 32) | (uint64_t(c) << 1) | uint64_t(a < b);
      }
    });
    auto upper = [](uint64_t key) { return uint32_t(key >> 32); };
    auto corner = [](uint64_t key) { return uint32_t(key) >> 1; };
    auto forward = [](uint64_t key) { return (key & 1) != 0; };
    serial_chunks(nv_in, kSerialChunk, [&](size_t first, size_t last) {
      for (uint32_t v = uint32_t(first); v < last; ++v) {
        const auto begin = keyed.begin() + bucket_start[v],
                   end = keyed.begin() + bucket_start[v + 1];
        // A bucket holds a vertex's few edges: insertion sort, without std::sort's set-up.
        if (end - begin <= 16) {
          for (auto i = begin + (begin != end); i < end; ++i)
            for (auto j = i; j != begin && *(j - 1) > *j; --j) std::iter_swap(j - 1, j);
        } else {
          std::sort(begin, end);
        }
        for (auto g = begin; g != end;) {
          auto g_end = g + 1;
          while (g_end != end && upper(*g_end) == upper(*g)) ++g_end;
          const size_t uses = size_t(g_end - g);
          if (uses == 2 && forward(g[0]) != forward(g[1])) {
            mate[corner(g[0])] = corner(g[1]);
            mate[corner(g[1])] = corner(g[0]);
          } else if (uses >= 2) {
            const uint32_t a = forward(g[0]) ? v : upper(g[0]), b = forward(g[0]) ? upper(g[0]) : v;
            if (uses > 2) {
              ++report.non_manifold_edges;
              if (reject) {
                std::ostringstream msg;
                msg << "edge (" << std::min(a, b) << ", " << std::max(a, b) << ") is shared by "
                    << uses << " faces (";
                for (auto it = g; it != g_end; ++it)
                  msg << (it == g ? "" : ", ") << input_face_of(corner(*it));
                msg << "); a manifold edge belongs to at most 2 faces";
                throw InputError(msg.str());
              }
            } else {
              ++report.inconsistent_edges;
              if (reject)
                throw InputError("faces " + std::to_string(input_face_of(corner(g[0]))) + " and " +
                                 std::to_string(input_face_of(corner(g[1]))) +
                                 " both run along edge " + std::to_string(a) + " -> " +
                                 std::to_string(b) +
                                 " in the same direction: their orientations are inconsistent");
            }
            // Split: glue the first use to the first use running the other way; the rest
            // become boundary edges.
            for (auto it = g + 1; it != g_end; ++it)
              if (forward(*it) != forward(*g)) {
                mate[corner(*g)] = corner(*it);
                mate[corner(*it)] = corner(*g);
                break;
              }
          }
          g = g_end;
        }
      }
    });
  }

  // 3. Fans: the corners around a vertex joined across glued edges. Corner c's successor in
  // its fan is next(mate(c)) and its predecessor mate(prev(c)), so a fan is a path or a cycle,
  // walked both ways from its first corner. A vertex with more than one fan is non-manifold;
  // each further fan, in the order of its first corner, gets its own copy of the vertex.
  std::vector<uint32_t>& origin = result.vertex_origin;
  origin.resize(nv_in);
  std::iota(origin.begin(), origin.end(), 0u);
  {
    std::vector<uint32_t> fan_vertex(nc, kNone);
    std::vector<uint8_t> used(nv_in, 0), non_manifold(nv_in, 0);
    serial_chunks(nc, kSerialChunk, [&](size_t begin, size_t end) {
      for (uint32_t c = uint32_t(begin); c < end; ++c) {
        if (fan_vertex[c] != kNone) continue;
        const uint32_t v = cv[c];
        uint32_t w = v;
        if (!used[v]) {
          used[v] = 1;
        } else {
          if (reject)
            throw InputError("vertex " + std::to_string(v) +
                             " is non-manifold: its faces form several fans that meet only at "
                             "this vertex");
          if (!non_manifold[v]) {
            non_manifold[v] = 1;
            ++report.non_manifold_vertices;
          }
          w = uint32_t(origin.size());
          origin.push_back(v);
        }
        fan_vertex[c] = w;
        for (uint32_t d = c; mate[d] != kNone;) {
          d = next_corner(mate[d]);
          if (fan_vertex[d] != kNone) break;  // back at c: a closed fan
          fan_vertex[d] = w;
        }
        for (uint32_t d = c; mate[prev_corner(d)] != kNone;) {
          d = mate[prev_corner(d)];
          if (fan_vertex[d] != kNone) break;
          fan_vertex[d] = w;
        }
      }
    });
    cv.swap(fan_vertex);
    report.added_vertices = origin.size() - nv_in;
  }
  const uint32_t nv = uint32_t(origin.size());

  // 4. Halfedges. Corner c owns the halfedge from cv[c] to cv[next(c)].
  std::vector<uint32_t> he(nc);
  uint32_t ne = 0;
  serial_chunks(nc, kSerialChunk, [&](size_t begin, size_t end) {
    for (uint32_t c = uint32_t(begin); c < end; ++c) {
      if (mate[c] == kNone) {
        he[c] = 2 * ne++;
      } else if (c < mate[c]) {
        he[c] = 2 * ne;
        he[mate[c]] = 2 * ne + 1;
        ++ne;
      }
    }
  });
  HalfedgeMesh& mesh = result.mesh;
  mesh.resize_for_build(nv, ne, nf);
  auto& hconn = mesh.halfedge_connectivity();
  auto& vconn = mesh.vertex_connectivity();
  auto& fconn = mesh.face_connectivity();
  std::vector<HalfedgeId> boundary_out(nv);
  serial_chunks(nf, kSerialChunk, [&](size_t begin, size_t end) {
    for (uint32_t f = uint32_t(begin); f < end; ++f) {
      const uint32_t b = offsets[f], e = offsets[f + 1];
      fconn[f].halfedge = HalfedgeId(he[b]);
      for (uint32_t c = b; c < e; ++c) {
        const uint32_t n = next_corner(c), p = prev_corner(c);
        auto& h = hconn[he[c]];
        h.to_vertex = VertexId(cv[n]);
        h.next = HalfedgeId(he[n]);
        h.prev = HalfedgeId(he[p]);
        h.face = FaceId(f);
        if (!vconn[cv[c]].halfedge.is_valid()) vconn[cv[c]].halfedge = HalfedgeId(he[c]);
        if (mate[c] == kNone) {
          const uint32_t o = he[c] ^ 1u;
          hconn[o].to_vertex = VertexId(cv[c]);
          hconn[o].face = FaceId();
          boundary_out[cv[n]] = HalfedgeId(o);
        }
      }
    }
  });
  for (uint32_t c = 0; c < nc; ++c) {
    if (mate[c] != kNone) continue;
    const HalfedgeId b(he[c] ^ 1u);
    const HalfedgeId n = boundary_out[hconn[b.idx()].to_vertex.idx()];
    mesh.set_next(b, n);
  }
  for (uint32_t v = 0; v < nv; ++v)
    if (boundary_out[v].is_valid()) vconn[v].halfedge = boundary_out[v];

  // 5. Geometry and attributes.
  auto& points = mesh.positions();
  for (uint32_t v = 0; v < nv; ++v) points[v] = soup.positions[origin[v]];
  if (!soup.normals.empty()) {
    auto p = mesh.add_vertex_property<Vec3>("v:normal");
    for (uint32_t v = 0; v < nv; ++v) p.vector()[v] = soup.normals[origin[v]];
  }
  if (!soup.colors.empty()) {
    auto p = mesh.add_vertex_property<Eigen::Vector3f>("v:color");
    for (uint32_t v = 0; v < nv; ++v) p.vector()[v] = soup.colors[origin[v]];
  }
  if (!soup.texcoords.empty()) {
    auto p = mesh.add_vertex_property<Vec2>("v:texcoord");
    for (uint32_t v = 0; v < nv; ++v) p.vector()[v] = soup.texcoords[origin[v]];
  }
  if (!soup.corner_texcoords.empty()) {
    auto p = mesh.add_halfedge_property<Vec2>("h:texcoord", Vec2::Zero());
    for (uint32_t c = 0; c < nc; ++c)
      p.vector()[he[prev_corner(c)]] = soup.corner_texcoords[corner_src[c]];
  }
  for (const auto& s : soup.vertex_scalars) {
    auto p = mesh.add_vertex_property<double>("v:" + s.name);
    if (!p) continue;  // a repeated name: the first one wins
    for (uint32_t v = 0; v < nv; ++v) p.vector()[v] = s.values[origin[v]];
  }
  for (const auto& s : soup.face_scalars) {
    auto p = mesh.add_face_property<double>("f:" + s.name);
    if (!p) continue;
    for (uint32_t f = 0; f < nf; ++f) p.vector()[f] = s.values[kept_faces[f]];
  }
  return result;
}

namespace {

// The scalar properties named prefix + name (prefix: "v:" or "f:") as fields over elements.
template <class Element, class Get>
void add_scalar_fields(const std::vector<std::string>& names, const char* prefix, Get get,
                       const std::vector<Element>& elements, std::vector<ScalarField>& fields) {
  for (const std::string& name : names) {
    auto property = get(name);
    if (!property || name.rfind(prefix, 0) != 0) continue;
    ScalarField field{name.substr(2), {}};
    field.values.reserve(elements.size());
    for (Element e : elements) field.values.push_back(property[e]);
    fields.push_back(std::move(field));
  }
}

}  // namespace

void add_soup_attributes(const HalfedgeMesh& mesh, const std::vector<VertexId>& vertices,
                         const std::vector<FaceId>& faces, PolygonSoup& soup) {
  if (auto p = mesh.get_vertex_property<Vec3>("v:normal"))
    for (VertexId v : vertices) soup.normals.push_back(p[v]);
  if (auto p = mesh.get_vertex_property<Eigen::Vector3f>("v:color"))
    for (VertexId v : vertices) soup.colors.push_back(p[v]);
  if (auto p = mesh.get_vertex_property<Vec2>("v:texcoord"))
    for (VertexId v : vertices) soup.texcoords.push_back(p[v]);
  add_scalar_fields(
      mesh.vertex_property_names(),
      "v:", [&](const std::string& name) { return mesh.get_vertex_property<double>(name); },
      vertices, soup.vertex_scalars);
  add_scalar_fields(
      mesh.face_property_names(),
      "f:", [&](const std::string& name) { return mesh.get_face_property<double>(name); }, faces,
      soup.face_scalars);
}

PolygonSoup to_soup(const HalfedgeMesh& mesh) {
  PolygonSoup soup;
  std::vector<uint32_t> index(mesh.vertices_size(), kNone);
  std::vector<VertexId> live;
  live.reserve(mesh.n_vertices());
  for (VertexId v : mesh.vertices()) {
    index[v.idx()] = uint32_t(live.size());
    live.push_back(v);
  }
  soup.positions.reserve(live.size());
  for (VertexId v : live) soup.positions.push_back(mesh.position(v));

  auto htex = mesh.get_halfedge_property<Vec2>("h:texcoord");
  soup.face_offsets.reserve(mesh.n_faces() + 1);
  soup.face_vertices.reserve(3 * mesh.n_faces());
  std::vector<FaceId> live_faces;
  live_faces.reserve(mesh.n_faces());
  for (FaceId f : mesh.faces()) {
    live_faces.push_back(f);
    for (HalfedgeId h : mesh.halfedges(f)) {
      soup.face_vertices.push_back(index[mesh.from_vertex(h).idx()]);
      if (htex) soup.corner_texcoords.push_back(htex[mesh.prev(h)]);
    }
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  }
  add_soup_attributes(mesh, live, live_faces, soup);
  return soup;
}

BuildResult keep_faces(const HalfedgeMesh& mesh, const std::vector<char>& keep) {
  const PolygonSoup all = to_soup(mesh);  // faces in the order of mesh.faces()
  std::vector<char> kept_face;
  kept_face.reserve(all.num_faces());
  for (FaceId f : mesh.faces()) kept_face.push_back(keep[f.idx()]);
  std::vector<uint32_t> index(all.positions.size(), kNone);
  PolygonSoup soup;
  for (size_t f = 0; f < all.num_faces(); ++f) {
    if (!kept_face[f]) continue;
    for (uint32_t c = all.face_offsets[f]; c < all.face_offsets[f + 1]; ++c) {
      const uint32_t v = all.face_vertices[c];
      if (index[v] == kNone)
        index[v] = uint32_t(soup.positions.size()), soup.positions.push_back(all.positions[v]);
      soup.face_vertices.push_back(index[v]);
      if (!all.corner_texcoords.empty()) soup.corner_texcoords.push_back(all.corner_texcoords[c]);
    }
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  }
  // Per-vertex attributes follow the renumbering; per-face ones the kept faces.
  std::vector<uint32_t> origin(soup.positions.size());
  for (uint32_t v = 0; v < index.size(); ++v)
    if (index[v] != kNone) origin[index[v]] = v;
  auto pick = [&](const auto& values, auto& out) {
    if (values.empty()) return;
    for (uint32_t v : origin) out.push_back(values[v]);
  };
  pick(all.normals, soup.normals);
  pick(all.colors, soup.colors);
  pick(all.texcoords, soup.texcoords);
  for (const ScalarField& field : all.vertex_scalars) {
    soup.vertex_scalars.push_back({field.name, {}});
    pick(field.values, soup.vertex_scalars.back().values);
  }
  for (const ScalarField& field : all.face_scalars) {
    ScalarField kept{field.name, {}};
    for (size_t f = 0; f < all.num_faces(); ++f)
      if (kept_face[f]) kept.values.push_back(field.values[f]);
    soup.face_scalars.push_back(std::move(kept));
  }
  return build_mesh(soup);
}

HalfedgeMesh mesh_from_polygons(const std::vector<Vec3>& positions,
                                const std::vector<std::vector<uint32_t>>& faces) {
  PolygonSoup soup;
  soup.positions = positions;
  for (const auto& f : faces) soup.add_face(f.begin(), f.end());
  return build_mesh(soup, {NonManifoldPolicy::Reject}).mesh;
}

}  // namespace polylab
