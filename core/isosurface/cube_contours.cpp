#include "core/isosurface/cube_contours.h"

#include <algorithm>

namespace polylab {

const int kCubeEdge[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                              {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

namespace {

int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kCubeEdge[e][0] == a && kCubeEdge[e][1] == b) ||
        (kCubeEdge[e][0] == b && kCubeEdge[e][1] == a))
      return e;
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

bool edge_on_face(int e, int f) {
  for (int i = 0; i < 4; ++i)
    if (kFaces.edge[f][i] == e) return true;
  return false;
}

// Key: 8 inside bits (corner c inside when bit c is set), then 6 face bits (face f's inside
// corners are joined across it, where that face is ambiguous).
CubeContour make_contour(int inside, int joined) {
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
  CubeContour c;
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

// The faces whose inside corners are diagonal (ambiguous): only their bits of `joined` count.
int ambiguous_faces(int inside) {
  int mask = 0;
  for (int f = 0; f < 6; ++f) {
    const int* q = kFaces.corner[f];
    const int in0 = (inside >> q[0]) & 1, in1 = (inside >> q[1]) & 1;
    if (in0 == ((inside >> q[2]) & 1) && in1 == ((inside >> q[3]) & 1) && in0 != in1)
      mask |= 1 << f;
  }
  return mask;
}

struct Tables {
  std::vector<CubeContour> contour;  // [inside << 6 | joined]
  // Only the keys cube_contour makes, whose joined bits are all on ambiguous faces: 656 of the
  // 16384. The table is built on the first isosurface of a session, in WebAssembly in its
  // slow baseline code.
  Tables() : contour(256 * 64) {
    for (int inside = 0; inside < 256; ++inside) {
      const int mask = ambiguous_faces(inside);
      for (int joined = 0; joined < 64; ++joined)
        if ((joined & ~mask) == 0)
          contour[size_t(inside << 6 | joined)] = make_contour(inside, joined);
    }
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

const CubeContour& cube_contour(const float v[8], int inside) {
  // Asymptotic decider on the ambiguous faces: the saddle of the bilinear interpolant
  // (q0 q2 - q1 q3) / (q0 + q2 - q1 - q3) below the level joins the inside corners.
  const int ambiguous = ambiguous_faces(inside);
  int joined = 0;
  for (int f = 0; f < 6; ++f) {
    if (!((ambiguous >> f) & 1)) continue;
    const int* q = kFaces.corner[f];
    const double a = v[q[0]], b = v[q[1]], c = v[q[2]], d = v[q[3]];
    const double denominator = a + c - b - d;
    const double saddle = denominator != 0 ? (a * c - b * d) / denominator : 0;
    if (saddle < 0) joined |= 1 << f;
  }
  return tables().contour[size_t(inside << 6 | joined)];
}

void add_contour_triangles(const CubeContour& contour, const uint32_t vertex[12],
                           PolygonSoup& soup) {
  // Loops run clockwise seen from outside, so the triangles are reversed to face outward.
  auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
    if (a == b || b == c || a == c) return;
    soup.face_vertices.push_back(a);
    soup.face_vertices.push_back(c);
    soup.face_vertices.push_back(b);
    soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  };
  int start = 0;
  for (int l = 0; l < contour.loops; ++l) {
    const int m = contour.loop_size[l];
    if ((contour.centred >> l) & 1) {
      Vec3 centre = Vec3::Zero();
      for (int t = 0; t < m; ++t) centre += soup.positions[vertex[start + t]];
      const uint32_t c = uint32_t(soup.positions.size());
      soup.positions.push_back(centre / m);
      for (int t = 0; t < m; ++t) triangle(c, vertex[start + t], vertex[start + (t + 1) % m]);
    } else {
      for (int t = 1; t + 1 < m; ++t)
        triangle(vertex[start], vertex[start + t], vertex[start + t + 1]);
    }
    start += m;
  }
}

}  // namespace polylab
