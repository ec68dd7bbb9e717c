#include "core/isosurface/marching_cubes.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/mesh/build.h"

namespace polylab {

namespace {

// Corner c of a cube is at (c & 1, (c >> 1) & 1, (c >> 2) & 1). Edge e joins kEdge[e][0] to
// kEdge[e][1]; edges 0-3 run along x, 4-7 along y, 8-11 along z.
constexpr int kEdge[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                              {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kEdge[e][0] == a && kEdge[e][1] == b) || (kEdge[e][0] == b && kEdge[e][1] == a)) return e;
  return -1;
}

// The six faces, corners in counter-clockwise order seen from outside the cube.
struct Faces {
  int corner[6][4];
  int edge[6][4];  // edge[f][i] joins corner[f][i] and corner[f][(i + 1) % 4]
  Faces() {
    const int raw[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
    const Vec3 outward[6] = {-Vec3::UnitX(), Vec3::UnitX(),  -Vec3::UnitY(),
                             Vec3::UnitY(),  -Vec3::UnitZ(), Vec3::UnitZ()};
    auto pos = [](int c) { return Vec3(c & 1, (c >> 1) & 1, (c >> 2) & 1); };
    for (int f = 0; f < 6; ++f) {
      const Vec3 n = (pos(raw[f][1]) - pos(raw[f][0])).cross(pos(raw[f][2]) - pos(raw[f][1]));
      const bool ccw = n.dot(outward[f]) > 0;
      for (int i = 0; i < 4; ++i) corner[f][i] = ccw ? raw[f][i] : raw[f][3 - i];
      for (int i = 0; i < 4; ++i)
        edge[f][i] = std::max(0, edge_between(corner[f][i], corner[f][(i + 1) % 4]));
    }
  }
};
const Faces kFaces;

// The contour of one configuration: loops of crossed edges (at most 4 loops, 12 edges).
struct Contour {
  uint8_t count = 0;  // edges in all loops
  uint8_t loops = 0;
  uint8_t loop_size[4] = {};
  uint8_t edges[12] = {};
  /// Bit l: loop l crosses one cube face twice (an ambiguous face). A fan would draw a
  /// diagonal across that face, and the neighbour cube might draw the same one: such loops
  /// get a vertex at their centre instead, so every edge on a cube face is a contour segment.
  uint8_t centred = 0;
};

bool edge_on_face(int e, int f) {
  for (int i = 0; i < 4; ++i)
    if (kFaces.edge[f][i] == e) return true;
  return false;
}

// Key: 8 inside bits (corner c inside when bit c is set), then 6 face bits (face f's inside
// corners are joined across it, where that face is ambiguous).
Contour make_contour(int inside, int joined) {
  // On each face (corners q0..q3 counter-clockwise from outside), a crossing where the walk
  // leaves an inside corner is an exit, entering one an entry; each segment runs from an exit
  // to the entry that closes around the same corner region. next[exit edge] = entry edge.
  int next[12];
  for (int& n : next) n = -1;
  for (int f = 0; f < 6; ++f) {
    const int* q = kFaces.corner[f];
    bool in[4];
    for (int i = 0; i < 4; ++i) in[i] = (inside >> q[i]) & 1;
    auto e = [&](int i) { return kFaces.edge[f][i % 4]; };
    const bool ambiguous = in[0] == in[2] && in[1] == in[3] && in[0] != in[1];
    if (ambiguous) {
      // The inside corners are q0, q2 (shift so they are). Joined: the segments go around the
      // outside corners; separated: around the inside ones.
      const int s = in[0] ? 0 : 1;
      const bool join = (joined >> f) & 1;
      // Around inside corner q_s: entry e(s-1) -> exit e(s); exits link to the next entry.
      if (join) {  // around outside corners q_{s+1}, q_{s+3}: exit e(s) -> entry e(s+1)
        next[e(s)] = e(s + 1);
        next[e(s + 2)] = e(s + 3);
      } else {  // around inside corners: exit e(s) -> entry e(s+3), exit e(s+2) -> entry e(s+1)
        next[e(s)] = e(s + 3);
        next[e(s + 2)] = e(s + 1);
      }
      continue;
    }
    int exit_edge = -1, entry_edge = -1;
    for (int i = 0; i < 4; ++i) {
      if (in[i] && !in[(i + 1) % 4]) exit_edge = e(i);
      if (!in[i] && in[(i + 1) % 4]) entry_edge = e(i);
    }
    if (exit_edge >= 0) next[exit_edge] = entry_edge;
  }
  Contour c;
  bool used[12] = {};
  for (int start = 0; start < 12; ++start) {
    if (next[start] < 0 || used[start]) continue;
    int size = 0;
    for (int e = start; !used[e]; e = next[e]) {
      used[e] = true;
      c.edges[c.count++] = uint8_t(e);
      ++size;
    }
    // Does a face hold two non-adjacent crossings of this loop?
    const uint8_t* loop = c.edges + c.count - size;
    for (int f = 0; f < 6; ++f) {
      int on_face = 0;
      for (int i = 0; i < size; ++i) on_face += edge_on_face(loop[i], f);
      if (on_face > 2) c.centred |= uint8_t(1 << c.loops);
    }
    c.loop_size[c.loops++] = uint8_t(size);
  }
  return c;
}

struct Tables {
  std::vector<Contour> contour;  // [inside << 6 | joined]
  Tables() : contour(256 * 64) {
    for (int inside = 0; inside < 256; ++inside)
      for (int joined = 0; joined < 64; ++joined)
        contour[size_t(inside << 6 | joined)] = make_contour(inside, joined);
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

HalfedgeMesh marching_cubes(const ScalarGrid& grid, const MarchingCubesParams& params,
                            Progress& progress) {
  const Tables& table = tables();
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  if (nx < 2 || ny < 2 || nz < 2) throw InputError("marching cubes needs at least 2x2x2 nodes");
  const float iso = float(params.iso);
  PolygonSoup soup;
  // Vertex index of the crossing on each edge, for the node slices k (x and y edges, then z
  // edges up to slice k+1) and k+1: nodes of a slice are j * nx + i.
  const size_t slice = size_t(nx) * size_t(ny);
  std::vector<uint32_t> xy_low(2 * slice), xy_high(2 * slice), z_edges(slice);
  constexpr uint32_t kUnset = UINT32_MAX;
  auto crossing = [&](int i0, int j0, int k0, int i1, int j1, int k1) {
    const float a = grid.values[grid.index(i0, j0, k0)], b = grid.values[grid.index(i1, j1, k1)];
    const double t = double(iso - a) / double(b - a);
    soup.positions.push_back(grid.node(i0, j0, k0) +
                             t * (grid.node(i1, j1, k1) - grid.node(i0, j0, k0)));
    return uint32_t(soup.positions.size() - 1);
  };
  std::fill(xy_low.begin(), xy_low.end(), kUnset);
  for (int k = 0; k + 1 < nz; ++k) {
    progress.step(double(k) / (nz - 1), "marching cubes");
    std::fill(xy_high.begin(), xy_high.end(), kUnset);
    std::fill(z_edges.begin(), z_edges.end(), kUnset);
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        float v[8];
        int inside;
        if (!cell_corners(grid, i, j, k, iso, v, inside) || inside == 0 || inside == 255) continue;
        // Asymptotic decider on the ambiguous faces: the saddle of the bilinear interpolant
        // (q0 q2 - q1 q3) / (q0 + q2 - q1 - q3) below the level joins the inside corners.
        int joined = 0;
        for (int f = 0; f < 6; ++f) {
          const int* q = kFaces.corner[f];
          const bool in0 = (inside >> q[0]) & 1, in1 = (inside >> q[1]) & 1;
          if (in0 != ((inside >> q[2]) & 1) || in1 != ((inside >> q[3]) & 1) || in0 == in1)
            continue;
          const double a = v[q[0]] - iso, b = v[q[1]] - iso, c = v[q[2]] - iso, d = v[q[3]] - iso;
          const double denominator = a + c - b - d;
          const double saddle = denominator != 0 ? (a * c - b * d) / denominator : 0;
          if (saddle < 0) joined |= 1 << f;
        }
        const Contour& contour = table.contour[size_t(inside << 6 | joined)];
        uint32_t id[12];
        for (int n = 0; n < contour.count; ++n) {
          const int e = contour.edges[n];
          const int c0 = kEdge[e][0], c1 = kEdge[e][1];
          const int i0 = i + (c0 & 1), j0 = j + ((c0 >> 1) & 1), k0 = (c0 >> 2) & 1;
          const int i1 = i + (c1 & 1), j1 = j + ((c1 >> 1) & 1), k1 = (c1 >> 2) & 1;
          uint32_t* slot;
          if (k0 != k1)
            slot = &z_edges[size_t(j0) * nx + i0];
          else if (j0 != j1)
            slot = &(k0 ? xy_high : xy_low)[slice + size_t(j0) * nx + i0];
          else
            slot = &(k0 ? xy_high : xy_low)[size_t(j0) * nx + i0];
          if (*slot == kUnset) *slot = crossing(i0, j0, k + k0, i1, j1, k + k1);
          id[n] = *slot;
        }
        // Each loop as a fan (or around a centre vertex); loops run clockwise seen from
        // outside, so the triangles are reversed to face outward.
        int start = 0;
        for (int l = 0; l < contour.loops; ++l) {
          const int m = contour.loop_size[l];
          auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
            soup.face_vertices.push_back(a);
            soup.face_vertices.push_back(c);
            soup.face_vertices.push_back(b);
            soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
          };
          if ((contour.centred >> l) & 1) {
            Vec3 centre = Vec3::Zero();
            for (int t = 0; t < m; ++t) centre += soup.positions[id[start + t]];
            const uint32_t c = uint32_t(soup.positions.size());
            soup.positions.push_back(centre / m);
            for (int t = 0; t < m; ++t) triangle(c, id[start + t], id[start + (t + 1) % m]);
          } else {
            for (int t = 1; t + 1 < m; ++t) triangle(id[start], id[start + t], id[start + t + 1]);
          }
          start += m;
        }
      }
    std::swap(xy_low, xy_high);
  }
  progress.step(1.0, "marching cubes");
  return build_mesh(soup).mesh;
}

}  // namespace polylab
