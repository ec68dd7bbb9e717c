#include "core/delaunay/delaunay_2d.h"

#include <algorithm>
#include <deque>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "core/geometry/predicates.h"
#include "core/geometry/random.h"

namespace polylab {

namespace {

constexpr uint32_t kNone = UINT32_MAX;

// Index along a Hilbert curve over a 2^16 x 2^16 grid.
uint64_t hilbert_index(uint32_t x, uint32_t y) {
  const uint32_t n = 1u << 16;
  uint64_t d = 0;
  for (uint32_t s = n / 2; s > 0; s /= 2) {
    const uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += uint64_t(s) * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) x = n - 1 - x, y = n - 1 - y;
      std::swap(x, y);
    }
  }
  return d;
}

// Biased randomized insertion order: rounds of doubling size drawn at random, each round
// sorted along the Hilbert curve, so each point is near the last and the expected work stays
// O(n log n).
std::vector<uint32_t> insertion_order(const std::vector<Vec2>& p) {
  std::vector<uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  Random random(12345);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[random.below(i)]);
  Vec2 lo = p[0], hi = p[0];
  for (const Vec2& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec2 size = (hi - lo).cwiseMax(Vec2(1e-300, 1e-300));
  auto key = [&](uint32_t i) {
    const Vec2 t = (p[i] - lo).cwiseQuotient(size) * 65535.0;
    return hilbert_index(uint32_t(t.x()), uint32_t(t.y()));
  };
  std::vector<uint64_t> keys(p.size());
  for (uint32_t i = 0; i < p.size(); ++i) keys[i] = key(i);
  size_t begin = 0, end = std::min<size_t>(order.size(), 64);
  while (begin < order.size()) {
    std::sort(order.begin() + long(begin), order.begin() + long(end), [&](uint32_t a, uint32_t b) {
      return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
    });
    begin = end;
    end = std::min(order.size(), 2 * end);
  }
  return order;
}

struct Triangle {
  uint32_t v[3];
  uint32_t n[3];  // across the edge opposite v[i]
};

class Triangulation {
 public:
  explicit Triangulation(const std::vector<Vec2>& p) : p_(p), infinite_(uint32_t(p.size())) {}

  // From now on keeps a live triangle at every vertex, which inserting segments needs (the
  // point insertions do without it).
  void track_vertices() {
    std::vector<uint8_t> dead(t_.size(), 0);
    for (uint32_t t : free_) dead[t] = 1;
    at_vertex_.assign(p_.size(), kNone);
    for (uint32_t t = 0; t < t_.size(); ++t)
      if (!dead[t])
        for (uint32_t v : t_[t].v)
          if (v != infinite_) at_vertex_[v] = t;
  }

  bool ghost(uint32_t t) const {
    const Triangle& x = t_[t];
    return x.v[0] == infinite_ || x.v[1] == infinite_ || x.v[2] == infinite_;
  }

  // Whether p lies in t's open circumcircle; for a ghost on the hull edge a -> b, strictly
  // beyond the edge, or on it between a and b.
  bool conflict(uint32_t t, const Vec2& q) const {
    const Triangle& x = t_[t];
    if (!ghost(t)) return incircle(p_[x.v[0]], p_[x.v[1]], p_[x.v[2]], q) > 0;
    int i = 0;
    while (x.v[i] != infinite_) ++i;
    const Vec2 &a = p_[x.v[(i + 1) % 3]], &b = p_[x.v[(i + 2) % 3]];
    const int o = orient2d(a, b, q);
    if (o != 0) return o > 0;
    return (q - a).dot(b - a) > 0 && (q - b).dot(a - b) > 0;
  }

  uint32_t make(uint32_t a, uint32_t b, uint32_t c) {
    uint32_t t;
    if (!free_.empty()) {
      t = free_.back();
      free_.pop_back();
    } else {
      t = uint32_t(t_.size());
      t_.emplace_back();
      mark_.push_back(0);
    }
    t_[t] = {{a, b, c}, {kNone, kNone, kNone}};
    if (!at_vertex_.empty())
      for (uint32_t v : {a, b, c})
        if (v != infinite_) at_vertex_[v] = t;
    return t;
  }

  void start(uint32_t a, uint32_t b, uint32_t c) {
    if (orient2d(p_[a], p_[b], p_[c]) < 0) std::swap(b, c);
    const uint32_t f = make(a, b, c), g0 = make(b, a, infinite_), g1 = make(c, b, infinite_),
                   g2 = make(a, c, infinite_);
    // f's edge opposite a is (b, c): the ghost g1; opposite b (c, a): g2; opposite c: g0.
    t_[f].n[0] = g1, t_[f].n[1] = g2, t_[f].n[2] = g0;
    // Each ghost (x, y, inf): opposite inf is f; the other two are ghosts sharing the edges
    // to infinity.
    auto link_ghost = [&](uint32_t g, uint32_t next_ghost, uint32_t previous_ghost) {
      t_[g].n[2] = f;
      t_[g].n[0] = next_ghost;  // opposite x: edge (y, inf), shared with the ghost starting at y
      t_[g].n[1] = previous_ghost;  // opposite y: edge (inf, x), shared with the ghost ending at x
    };
    link_ghost(g0, g2, g1);  // (b, a): the ghost starting at a is g2 (a, c); ending at b is g1
    link_ghost(g1, g0, g2);  // (c, b): starting at b is g0; ending at c is g2
    link_ghost(g2, g1, g0);  // (a, c): starting at c is g1; ending at a is g0
    hint_ = f;
  }

  // A triangle containing q (or q's ghost if q is outside the hull), by a visibility walk.
  uint32_t locate(const Vec2& q) {
    uint32_t t = hint_;
    if (ghost(t)) {
      int i = 0;
      while (t_[t].v[i] != infinite_) ++i;
      t = t_[t].n[i];
    }
    for (;;) {
      if (ghost(t)) return t;
      const uint32_t first = uint32_t(walk_random_.below(3));
      bool moved = false;
      for (uint32_t k = 0; k < 3 && !moved; ++k) {
        const uint32_t i = (first + k) % 3;
        const Triangle& x = t_[t];
        if (orient2d(p_[x.v[(i + 1) % 3]], p_[x.v[(i + 2) % 3]], q) < 0) {
          t = x.n[i];
          moved = true;
        }
      }
      if (!moved) return t;
    }
  }

  // Inserts point i; returns i, or the point already at its place.
  uint32_t insert(uint32_t i) {
    const Vec2& q = p_[i];
    const uint32_t t0 = locate(q);
    for (uint32_t v : t_[t0].v)
      if (v != infinite_ && p_[v] == q) return v;
    // The cavity: the triangles in conflict, found across edges from t0.
    ++round_;
    cavity_.assign(1, t0);
    mark_[t0] = 2 * round_;  // even: in conflict; odd: tested and not
    boundary_.clear();
    for (size_t k = 0; k < cavity_.size(); ++k) {
      const uint32_t t = cavity_[k];
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t nb = t_[t].n[e];
        if (mark_[nb] == 2 * round_) continue;
        if (mark_[nb] != 2 * round_ + 1) {
          if (conflict(nb, q)) {
            mark_[nb] = 2 * round_;
            cavity_.push_back(nb);
            continue;
          }
          mark_[nb] = 2 * round_ + 1;
        }
        boundary_.push_back({t, e});
      }
    }
    // A new triangle (u, w, q) on every boundary edge u -> w, joined to the triangle outside
    // it and, around q, to the new ones before and after it.
    created_.clear();
    for (const auto& [t, e] : boundary_) {
      const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3], outside = t_[t].n[e];
      const uint32_t nt = make(u, w, i);
      t_[nt].n[2] = outside;
      for (uint32_t& back : t_[outside].n)
        if (back == t) back = nt;
      created_.push_back(nt);
    }
    for (uint32_t nt : created_) {
      const uint32_t u = t_[nt].v[0], w = t_[nt].v[1];
      for (uint32_t other : created_) {
        if (t_[other].v[0] == w) t_[nt].n[0] = other;  // edge (w, q)
        if (t_[other].v[1] == u) t_[nt].n[1] = other;  // edge (q, u)
      }
    }
    for (uint32_t t : cavity_) free_.push_back(t);
    hint_ = created_.back();
    return i;
  }

  // Makes a -> b an edge of the triangulation and keeps it (Anglada 1997): the triangles the
  // segment crosses are removed and the pseudo-polygons on its two sides retriangulated,
  // constrained Delaunay. A vertex on the segment splits it. InputError if it crosses a kept
  // edge.
  void insert_constraint(uint32_t a, uint32_t b) {
    while (a != b) {
      // Around a: the triangle whose far edge the segment crosses, or an edge along it.
      uint32_t t = at_vertex_[a], first = t, next_vertex = kNone;
      uint32_t left = kNone, right = kNone;
      do {
        const Triangle& x = t_[t];
        int i = 0;
        while (x.v[i] != a) ++i;
        const uint32_t u = x.v[(i + 1) % 3], w = x.v[(i + 2) % 3];
        if (u != infinite_ && w != infinite_) {
          const int ou = orient2d(p_[a], p_[b], p_[u]), ow = orient2d(p_[a], p_[b], p_[w]);
          auto ahead = [&](uint32_t v) { return (p_[v] - p_[a]).dot(p_[b] - p_[a]) > 0; };
          if (ou == 0 && ahead(u))
            next_vertex = u;
          else if (ow == 0 && ahead(w))
            next_vertex = w;
          else if (ou < 0 && ow > 0)
            left = w, right = u;  // u right of a -> b, w left
          if (next_vertex != kNone || left != kNone) break;
        }
        t = x.n[(i + 2) % 3];  // on around a, across its edge a -> u
      } while (t != first);
      if (next_vertex != kNone) {
        // Along an edge of the triangulation (to b, or to a vertex on the way).
        kept_.insert(key(a, next_vertex));
        a = next_vertex;
        continue;
      }
      if (left == kNone) throw Error("constrained Delaunay: lost the segment's way");
      // Walk through the triangles the segment crosses, collecting both sides' chains.
      std::vector<uint32_t> removed{t}, left_chain{left}, right_chain{right};
      uint32_t stop = kNone;
      for (;;) {
        if (kept_.count(key(left, right)))
          throw InputError("two constraints cross (vertices " + std::to_string(a) + "-" +
                           std::to_string(b) + " and " + std::to_string(left) + "-" +
                           std::to_string(right) + ")");
        // Across the crossed edge right -> left... the triangle on the far side.
        const Triangle& x = t_[t];
        int e = 0;
        while (!(x.v[(e + 1) % 3] == left && x.v[(e + 2) % 3] == right) &&
               !(x.v[(e + 1) % 3] == right && x.v[(e + 2) % 3] == left))
          ++e;
        t = x.n[e];
        removed.push_back(t);
        const Triangle& y = t_[t];
        uint32_t far = kNone;
        for (uint32_t v : y.v)
          if (v != left && v != right) far = v;
        if (far == b) break;
        const int o = orient2d(p_[a], p_[b], p_[far]);
        if (o == 0) {
          stop = far;  // a vertex on the segment: constrain up to it, then on from it
          break;
        }
        if (o > 0) {
          left = far;
          left_chain.push_back(far);
        } else {
          right = far;
          right_chain.push_back(far);
        }
      }
      const uint32_t end = stop == kNone ? b : stop;
      retriangulate(removed, a, end, left_chain, right_chain);
      kept_.insert(key(a, end));
      a = end;
    }
  }

  bool kept(uint32_t u, uint32_t w) const { return kept_.count(key(u, w)) > 0; }

  // The finite triangles; with `inside_only`, those inside the kept edges: an odd number of
  // kept edges away from the outside of the hull (so holes stay holes).
  std::vector<std::array<uint32_t, 3>> finite_triangles(bool inside_only) const {
    std::vector<uint8_t> dead(t_.size(), 0);
    for (uint32_t t : free_) dead[t] = 1;
    std::vector<int> depth(t_.size(), -1);
    if (inside_only) {
      // Fewest kept edges crossed from outside (a 0-1 breadth-first search).
      std::deque<uint32_t> queue;
      for (uint32_t t = 0; t < t_.size(); ++t)
        if (!dead[t] && ghost(t)) depth[t] = 0, queue.push_back(t);
      while (!queue.empty()) {
        const uint32_t t = queue.front();
        queue.pop_front();
        for (int e = 0; e < 3; ++e) {
          const uint32_t g = t_[t].n[e];
          const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3];
          const bool wall = u != infinite_ && w != infinite_ && kept(u, w);
          const int d = depth[t] + (wall ? 1 : 0);
          if (depth[g] >= 0 && depth[g] <= d) continue;
          depth[g] = d;
          wall ? queue.push_back(g) : queue.push_front(g);
        }
      }
    }
    std::vector<std::array<uint32_t, 3>> out;
    for (uint32_t t = 0; t < t_.size(); ++t)
      if (!dead[t] && !ghost(t) && (!inside_only || depth[t] % 2 == 1))
        out.push_back({t_[t].v[0], t_[t].v[1], t_[t].v[2]});
    return out;
  }

 private:
  struct Edge {
    uint32_t triangle, index;
  };

  static uint64_t key(uint32_t u, uint32_t w) {
    return u < w ? (uint64_t(u) << 32 | w) : (uint64_t(w) << 32 | u);
  }

  // Replaces the removed triangles by the constrained Delaunay triangulations of the polygon
  // a, left chain, end (left of the segment) and end, right chain reversed, a (right of it).
  void retriangulate(const std::vector<uint32_t>& removed, uint32_t a, uint32_t end,
                     const std::vector<uint32_t>& left_chain,
                     const std::vector<uint32_t>& right_chain) {
    // The triangles outside the removed ones, by the directed edge they share with them.
    std::unordered_map<uint64_t, uint32_t> outside;
    std::unordered_set<uint32_t> gone(removed.begin(), removed.end());
    for (uint32_t t : removed)
      for (int e = 0; e < 3; ++e)
        if (!gone.count(t_[t].n[e]))
          outside[directed(t_[t].v[(e + 1) % 3], t_[t].v[(e + 2) % 3])] = t_[t].n[e];
    for (uint32_t t : removed) free_.push_back(t);
    std::vector<uint32_t> made;
    // Left of a -> end the polygon runs end, ..., a seen from the segment: triangles (a, end, c)
    // are counter-clockwise for c on the left.
    fill(a, end, left_chain, made);
    std::vector<uint32_t> reversed(right_chain.rbegin(), right_chain.rend());
    fill(end, a, reversed, made);
    // Join: edges shared by two new triangles, and the others to the triangles outside.
    std::unordered_map<uint64_t, std::pair<uint32_t, int>> open;
    for (uint32_t t : made)
      for (int e = 0; e < 3; ++e) {
        const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3];
        const auto mate = open.find(directed(w, u));
        if (mate != open.end()) {
          t_[t].n[e] = mate->second.first;
          t_[mate->second.first].n[mate->second.second] = t;
          open.erase(mate);
        } else {
          open[directed(u, w)] = {t, e};
        }
      }
    for (const auto& [edge, side] : open) {
      const uint32_t u = uint32_t(edge >> 32), w = uint32_t(edge);
      const uint32_t o = outside.at(directed(u, w));
      t_[side.first].n[side.second] = o;
      // o's edge w -> u (it may touch the removed triangles along two edges).
      for (int k = 0; k < 3; ++k)
        if (t_[o].v[(k + 1) % 3] == w && t_[o].v[(k + 2) % 3] == u) t_[o].n[k] = side.first;
    }
    hint_ = made.back();
  }

  static uint64_t directed(uint32_t u, uint32_t w) { return uint64_t(u) << 32 | w; }

  // The constrained Delaunay triangulation of the pseudo-polygon on edge u -> w with the chain
  // of vertices left of it (in order from u's side): the chain vertex whose circle with u, w
  // holds no other, then both sides of it (Anglada 1997).
  void fill(uint32_t u, uint32_t w, const std::vector<uint32_t>& chain,
            std::vector<uint32_t>& made) {
    if (chain.empty()) return;
    size_t best = 0;
    for (size_t k = 1; k < chain.size(); ++k)
      if (incircle(p_[u], p_[w], p_[chain[best]], p_[chain[k]]) > 0) best = k;
    const uint32_t c = chain[best];
    made.push_back(make(u, w, c));
    fill(u, c, std::vector<uint32_t>(chain.begin(), chain.begin() + long(best)), made);
    fill(c, w, std::vector<uint32_t>(chain.begin() + long(best) + 1, chain.end()), made);
  }
  const std::vector<Vec2>& p_;
  const uint32_t infinite_;
  std::vector<Triangle> t_;
  std::vector<uint32_t> free_, cavity_, created_;
  std::vector<Edge> boundary_;
  std::vector<uint64_t> mark_;
  std::vector<uint32_t> at_vertex_;  // a live triangle at each vertex, once tracked
  std::unordered_set<uint64_t> kept_;
  uint64_t round_ = 0;
  uint32_t hint_ = 0;
  Random walk_random_{99};
};

}  // namespace

Delaunay2d delaunay_2d(const std::vector<Vec2>& points, const Delaunay2dParams& params,
                       Progress& progress) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not a number");
  if (points.size() < 3)
    throw InputError("a triangulation needs at least 3 points; there are " +
                     std::to_string(points.size()));
  const std::vector<uint32_t> order = insertion_order(points);
  // A first triangle: the first two distinct points and the first point off their line.
  size_t second = 1;
  while (second < order.size() && points[order[second]] == points[order[0]]) ++second;
  if (second == order.size()) throw InputError("all the points are at one place");
  size_t third = second + 1;
  while (third < order.size() &&
         orient2d(points[order[0]], points[order[second]], points[order[third]]) == 0)
    ++third;
  if (third == order.size())
    throw InputError("all the points lie on one line: there is no triangle to make");
  Triangulation tri(points);
  tri.start(order[0], order[second], order[third]);
  Delaunay2d out;
  std::vector<uint32_t> same(points.size());  // the inserted point at each point's place
  std::iota(same.begin(), same.end(), 0u);
  for (size_t k = 1; k < order.size(); ++k) {
    if (k == second || k == third) continue;
    if (k % 4096 == 0) progress.step(double(k) / double(order.size()), "inserting points");
    same[order[k]] = tri.insert(order[k]);
    out.duplicates += same[order[k]] != order[k];
  }
  same[order[0]] = order[0];
  for (size_t k = 1; k < second; ++k) same[order[k]] = order[0];
  if (!params.constraints.empty()) tri.track_vertices();
  for (const auto& [a, b] : params.constraints) {
    if (a >= points.size() || b >= points.size())
      throw InputError("a constraint names point " + std::to_string(std::max(a, b)) +
                       "; there are " + std::to_string(points.size()));
    if (same[a] != same[b]) tri.insert_constraint(same[a], same[b]);
  }
  out.triangles = tri.finite_triangles(params.inside_only);
  return out;
}

}  // namespace polylab
