#include "core/delaunay/alpha_shape.h"

#include <algorithm>
#include <deque>

#include "core/delaunay/delaunay_3d.h"

namespace polylab {

namespace {

// The squared circumradius of a tetrahedron (infinite when it is flat in doubles).
double circumradius2(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double det = 2 * u.dot(v.cross(w));
  if (det == 0) return INFINITY;
  const Vec3 x =
      (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) /
      det;
  return x.squaredNorm();
}

// The centre of a triangle's circumcircle, in its plane.
Vec3 triangle_circumcentre(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a, w = u.cross(v);
  return a + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2 * w.squaredNorm());
}

// Turns the triangles so that every edge two of them share runs opposite ways in the two:
// outward from the `fixed` ones (those bounding the solid), and from the first of each sheet
// that has none.
void orient_consistently(std::vector<std::array<uint32_t, 3>>& triangles,
                         const std::vector<uint8_t>& fixed) {
  struct Slot {
    uint64_t edge;
    uint32_t face;
  };
  std::vector<Slot> slots;
  for (uint32_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t u = triangles[f][k], w = triangles[f][(k + 1) % 3];
      slots.push_back({std::min(u, w) | uint64_t(std::max(u, w)) << 32, f});
    }
  std::sort(slots.begin(), slots.end(), [](const Slot& x, const Slot& y) {
    return x.edge != y.edge ? x.edge < y.edge : x.face < y.face;
  });
  // Neighbours across edges of exactly two triangles (three or more: no manifold to follow).
  std::vector<std::vector<uint32_t>> next(triangles.size());
  for (size_t k = 0; k < slots.size();) {
    size_t end = k;
    while (end < slots.size() && slots[end].edge == slots[k].edge) ++end;
    if (end - k == 2) {
      next[slots[k].face].push_back(slots[k + 1].face);
      next[slots[k + 1].face].push_back(slots[k].face);
    }
    k = end;
  }
  auto runs = [&](uint32_t f, uint32_t u, uint32_t w) {
    for (int k = 0; k < 3; ++k)
      if (triangles[f][k] == u && triangles[f][(k + 1) % 3] == w) return true;
    return false;
  };
  std::vector<uint8_t> seen(triangles.size(), 0);
  std::deque<uint32_t> queue;
  auto spread = [&]() {
    while (!queue.empty()) {
      const uint32_t f = queue.front();
      queue.pop_front();
      for (uint32_t g : next[f]) {
        if (seen[g]) continue;
        seen[g] = 1;
        for (int k = 0; k < 3; ++k) {
          const uint32_t u = triangles[f][k], w = triangles[f][(k + 1) % 3];
          if (runs(g, u, w)) std::swap(triangles[g][1], triangles[g][2]);
        }
        queue.push_back(g);
      }
    }
  };
  for (uint32_t f = 0; f < triangles.size(); ++f)
    if (fixed[f]) seen[f] = 1, queue.push_back(f);
  spread();
  for (uint32_t f = 0; f < triangles.size(); ++f)
    if (!seen[f]) {
      seen[f] = 1;
      queue.push_back(f);
      spread();
    }
}

}  // namespace

AlphaShape alpha_shape(const std::vector<Vec3>& points, double alpha, Progress& progress) {
  if (!(alpha > 0)) throw InputError("alpha must be greater than 0");
  const Delaunay3d d = delaunay_3d(points, progress);
  progress.step(1, "alpha complex");
  AlphaShape out;
  const size_t n = d.tetrahedra.size();
  out.tetrahedra = n;
  out.duplicates = d.duplicates;
  const double alpha2 = alpha * alpha;
  std::vector<uint8_t> solid(n);
  for (size_t t = 0; t < n; ++t) {
    const auto& v = d.tetrahedra[t];
    solid[t] = circumradius2(points[v[0]], points[v[1]], points[v[2]], points[v[3]]) < alpha2;
    out.solid_tetrahedra += solid[t];
  }
  auto corners = [&](uint32_t t, int i) {
    const auto o = face_opposite(i);
    return std::array<uint32_t, 3>{d.tetrahedra[t][o[0]], d.tetrahedra[t][o[1]],
                                   d.tetrahedra[t][o[2]]};
  };
  // The triangles of the complex, by (tetrahedron, face) from both sides.
  std::vector<uint8_t> in_complex(4 * n, 0);
  for (uint32_t t = 0; t < n; ++t)
    for (int i = 0; i < 4; ++i) {
      const uint32_t other = d.neighbours[t][i];
      if (other != Delaunay3d::kHull && other < t) continue;  // each face once
      bool in = solid[t] || (other != Delaunay3d::kHull && solid[other]);
      if (!in) {
        // Small, and its smallest circumsphere empty, which in a Delaunay tetrahedralization
        // the corners across it from either side tell.
        const auto face = corners(t, i);
        const Vec3 &a = points[face[0]], &b = points[face[1]], &c = points[face[2]];
        const Vec3 centre = triangle_circumcentre(a, b, c);
        const double r2 = (a - centre).squaredNorm();
        bool attached = !(r2 < alpha2) || (points[d.tetrahedra[t][i]] - centre).squaredNorm() < r2;
        if (other != Delaunay3d::kHull)
          for (uint32_t v : d.tetrahedra[other])
            if (v != face[0] && v != face[1] && v != face[2])
              attached = attached || (points[v] - centre).squaredNorm() < r2;
        in = !attached;
      }
      in_complex[4 * t + i] = in;
      if (other != Delaunay3d::kHull)
        for (int k = 0; k < 4; ++k)
          if (d.neighbours[other][k] == t) in_complex[4 * other + k] = in;
    }
  // The outside: what an empty ball reaches from far away without passing the complex.
  std::vector<uint8_t> outside(n, 0);
  std::deque<uint32_t> queue;
  for (uint32_t t = 0; t < n; ++t)
    for (int i = 0; i < 4; ++i)
      if (d.neighbours[t][i] == Delaunay3d::kHull && !in_complex[4 * t + i] && !solid[t] &&
          !outside[t])
        outside[t] = 1, queue.push_back(t);
  while (!queue.empty()) {
    const uint32_t t = queue.front();
    queue.pop_front();
    for (int i = 0; i < 4; ++i) {
      const uint32_t other = d.neighbours[t][i];
      if (other == Delaunay3d::kHull || in_complex[4 * t + i] || solid[other] || outside[other])
        continue;
      outside[other] = 1;
      queue.push_back(other);
    }
  }
  // The surface: triangles of the complex with the outside on a side, facing it. Where the
  // outside is on both sides (a sheet), they face one way across the sheet.
  std::vector<uint8_t> fixed;
  for (uint32_t t = 0; t < n; ++t)
    for (int i = 0; i < 4; ++i) {
      if (!in_complex[4 * t + i]) continue;
      const uint32_t other = d.neighbours[t][i];
      if (other != Delaunay3d::kHull && other < t) continue;
      const bool out_there = other == Delaunay3d::kHull || outside[other];
      if (!outside[t] && !out_there) continue;       // a void inside, or inside the solid
      std::array<uint32_t, 3> face = corners(t, i);  // facing out of t
      if (outside[t] && !out_there) std::swap(face[1], face[2]);
      out.triangles.push_back(face);
      fixed.push_back(outside[t] != out_there);
    }
  orient_consistently(out.triangles, fixed);
  return out;
}

}  // namespace polylab
