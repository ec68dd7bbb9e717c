#include "core/delaunay/voronoi.h"

#include <algorithm>
#include <map>
#include <tuple>
#include <unordered_map>

namespace polylab {

namespace {

uint64_t edge_key(uint32_t u, uint32_t w) {
  return uint64_t(u) << 32 | w;
}

// Where p -> q crosses the line coordinate[axis] = value, computed from the endpoints in a
// fixed order so that the two cells sharing the segment get the same bits.
Vec2 crossing(Vec2 p, Vec2 q, int axis, double value) {
  if (std::tie(q.x(), q.y()) < std::tie(p.x(), p.y())) std::swap(p, q);
  const double t = (value - p[axis]) / (q[axis] - p[axis]);
  Vec2 r = p + t * (q - p);
  r[axis] = value;
  return r;
}

// Sutherland-Hodgman: the part of a convex polygon inside the box.
std::vector<Vec2> clip(std::vector<Vec2> polygon, const Vec2& lo, const Vec2& hi) {
  for (int axis = 0; axis < 2; ++axis)
    for (const bool upper : {false, true}) {
      const double value = upper ? hi[axis] : lo[axis];
      auto inside = [&](const Vec2& p) { return upper ? p[axis] <= value : p[axis] >= value; };
      std::vector<Vec2> out;
      for (size_t i = 0; i < polygon.size(); ++i) {
        const Vec2 &p = polygon[i], &q = polygon[(i + 1) % polygon.size()];
        if (inside(p)) out.push_back(p);
        if (inside(p) != inside(q)) out.push_back(crossing(p, q, axis, value));
      }
      polygon = std::move(out);
    }
  return polygon;
}

}  // namespace

Vec2 circumcentre(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double l1 = ab.squaredNorm(), l2 = ac.squaredNorm();
  return a + Vec2(ac.y() * l1 - ab.y() * l2, ab.x() * l2 - ac.x() * l1) / d;
}

VoronoiCells voronoi_cells(const std::vector<Vec2>& points, const Delaunay2d& d, const Vec2& lo,
                           const Vec2& hi) {
  // Triangles by their directed edges, and one triangle at each vertex.
  std::unordered_map<uint64_t, uint32_t> by_edge;
  std::vector<uint32_t> at(points.size(), UINT32_MAX);
  std::vector<Vec2> centre(d.triangles.size());
  for (uint32_t t = 0; t < d.triangles.size(); ++t) {
    const auto& x = d.triangles[t];
    for (int k = 0; k < 3; ++k) {
      by_edge[edge_key(x[k], x[(k + 1) % 3])] = t;
      at[x[k]] = t;
    }
    centre[t] = circumcentre(points[x[0]], points[x[1]], points[x[2]]);
  }
  const double reach = 10 * ((hi - lo).norm() + 1);
  auto corner_after = [&](uint32_t t, uint32_t v) {  // t = (v, a, b): returns {a, b}
    const auto& x = d.triangles[t];
    int k = 0;
    while (x[k] != v) ++k;
    return std::pair{x[(k + 1) % 3], x[(k + 2) % 3]};
  };
  VoronoiCells out;
  // Cells share vertices by their exact coordinates.
  std::map<std::pair<double, double>, uint32_t> vertex_at;
  auto vertex = [&](const Vec2& p) {
    const auto [it, fresh] =
        vertex_at.emplace(std::pair{p.x(), p.y()}, uint32_t(out.vertices.size()));
    if (fresh) out.vertices.push_back(p);
    return it->second;
  };
  std::vector<uint32_t> fan;
  for (uint32_t v = 0; v < points.size(); ++v) {
    if (at[v] == UINT32_MAX) continue;
    // Back clockwise to the first triangle (a hull site's), then the fan counter-clockwise:
    // the triangle after (v, a, b) holds the edge v -> b.
    uint32_t t = at[v];
    bool hull = false;
    for (size_t guard = 0; guard <= d.triangles.size(); ++guard) {
      const auto back = by_edge.find(edge_key(corner_after(t, v).first, v));
      if (back == by_edge.end()) {
        hull = true;
        break;
      }
      t = back->second;
      if (t == at[v]) break;
    }
    fan.assign(1, t);
    for (;;) {
      const auto next = by_edge.find(edge_key(v, corner_after(fan.back(), v).second));
      if (next == by_edge.end() || next->second == fan.front()) break;
      fan.push_back(next->second);
    }
    std::vector<Vec2> polygon;
    for (uint32_t f : fan) polygon.push_back(centre[f]);
    if (hull) {
      // Out along the outward normals of the two hull edges at v, past the box.
      const Vec2 first = points[corner_after(fan.front(), v).first] - points[v];
      const Vec2 last = points[v] - points[corner_after(fan.back(), v).second];
      polygon.push_back(centre[fan.back()] + reach * Vec2(last.y(), -last.x()).normalized());
      polygon.push_back(centre[fan.front()] + reach * Vec2(first.y(), -first.x()).normalized());
    }
    std::vector<uint32_t> cell;
    for (const Vec2& p : clip(polygon, lo, hi)) {
      const uint32_t i = vertex(p);
      if (cell.empty() || cell.back() != i) cell.push_back(i);
    }
    while (cell.size() > 1 && cell.back() == cell.front()) cell.pop_back();
    if (cell.size() < 3) continue;
    out.cells.push_back(std::move(cell));
    out.site.push_back(v);
  }
  return out;
}

}  // namespace polylab
