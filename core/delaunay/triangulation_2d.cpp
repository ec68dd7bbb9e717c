#include "core/delaunay/triangulation_2d.h"

#include "core/error.h"

#include <algorithm>
#include <deque>
#include <string>
#include <unordered_map>

#include "core/geometry/predicates.h"

namespace polylab {

void Triangulation2d::reserve(size_t n) {
  // 2n - h - 2 finite triangles and h ghosts; a cavity's triangles are freed after its new
  // ones are made, so a few more.
  const size_t triangles = 2 * n + 64;
  t_.reserve(triangles);
  mark_.reserve(triangles);
  dead_.reserve(triangles);
  inside_.reserve(triangles);
  free_.reserve(64);
}

void Triangulation2d::renumber(const std::vector<uint32_t>& index, std::vector<Vec2> points) {
  for (Triangle& x : t_)
    for (uint32_t& v : x.v)
      if (v != kInfiniteVertex && v < index.size()) v = index[v];
  p_ = std::move(points);
  if (!at_vertex_.empty()) track_vertices();
}

void Triangulation2d::track_vertices() {
  at_vertex_.assign(p_.size(), kNone);
  for (uint32_t t = 0; t < t_.size(); ++t)
    if (!dead_[t])
      for (uint32_t v : t_[t].v)
        if (v != kInfiniteVertex) at_vertex_[v] = t;
}

bool Triangulation2d::conflict(uint32_t t, const Vec2& q) const {
  const Triangle& x = t_[t];
  if (!ghost(t)) return incircle(p_[x.v[0]], p_[x.v[1]], p_[x.v[2]], q) > 0;
  int i = 0;
  while (x.v[i] != kInfiniteVertex) ++i;
  const Vec2 &a = p_[x.v[(i + 1) % 3]], &b = p_[x.v[(i + 2) % 3]];
  const int o = orient2d(a, b, q);
  if (o != 0) return o > 0;
  return (q - a).dot(b - a) > 0 && (q - b).dot(a - b) > 0;
}

uint32_t Triangulation2d::make(uint32_t a, uint32_t b, uint32_t c) {
  uint32_t t;
  if (!free_.empty()) {
    t = free_.back();
    free_.pop_back();
  } else {
    t = uint32_t(t_.size());
    t_.emplace_back();
    mark_.push_back(0);
    dead_.push_back(0);
    inside_.push_back(0);
  }
  t_[t] = {{a, b, c}, {kNone, kNone, kNone}};
  dead_[t] = 0;
  inside_[t] = 0;
  if (!at_vertex_.empty())
    for (uint32_t v : {a, b, c})
      if (v != kInfiniteVertex) at_vertex_[v] = t;
  return t;
}

void Triangulation2d::release(uint32_t t) {
  dead_[t] = 1;
  free_.push_back(t);
}

void Triangulation2d::start(uint32_t a, uint32_t b, uint32_t c) {
  if (orient2d(p_[a], p_[b], p_[c]) < 0) std::swap(b, c);
  const uint32_t f = make(a, b, c), g0 = make(b, a, kInfiniteVertex),
                 g1 = make(c, b, kInfiniteVertex), g2 = make(a, c, kInfiniteVertex);
  // f's edge opposite a is (b, c): the ghost g1; opposite b (c, a): g2; opposite c: g0.
  t_[f].n[0] = g1, t_[f].n[1] = g2, t_[f].n[2] = g0;
  // Each ghost (x, y, inf): opposite inf is f; the other two are ghosts sharing the edges
  // to infinity.
  auto link_ghost = [&](uint32_t g, uint32_t next_ghost, uint32_t previous_ghost) {
    t_[g].n[2] = f;
    t_[g].n[0] = next_ghost;      // opposite x: edge (y, inf), shared with the ghost starting at y
    t_[g].n[1] = previous_ghost;  // opposite y: edge (inf, x), shared with the ghost ending at x
  };
  link_ghost(g0, g2, g1);  // (b, a): the ghost starting at a is g2 (a, c); ending at b is g1
  link_ghost(g1, g0, g2);  // (c, b): starting at b is g0; ending at c is g2
  link_ghost(g2, g1, g0);  // (a, c): starting at c is g1; ending at a is g0
  hint_ = f;
}

uint32_t Triangulation2d::locate(const Vec2& q, uint32_t from) {
  uint32_t t = from == kNone ? hint_ : from;
  if (ghost(t)) {
    int i = 0;
    while (t_[t].v[i] != kInfiniteVertex) ++i;
    t = t_[t].n[i];
  }
  uint32_t came_from = kNone;  // q is on the inner side of the edge walked through
  for (;;) {
    if (ghost(t)) return t;
    // A random first edge (the remembering stochastic walk of Devillers, Pion and Teillaud
    // 2002), which ends in any triangulation, constrained ones too.
    walk_state_ ^= walk_state_ << 13, walk_state_ ^= walk_state_ >> 17,
        walk_state_ ^= walk_state_ << 5;
    const uint32_t first = uint32_t((uint64_t(walk_state_) * 3) >> 32);
    const Triangle& x = t_[t];
    uint32_t next = kNone;
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t i = (first + k) % 3;
      if (x.n[i] == came_from) continue;
      if (orient2d(p_[x.v[(i + 1) % 3]], p_[x.v[(i + 2) % 3]], q) < 0) {
        next = x.n[i];
        break;
      }
    }
    if (next == kNone) return t;
    came_from = t;
    t = next;
  }
}

void Triangulation2d::find_cavity(uint32_t t0, const Vec2& q) {
  ++round_;
  cavity_.assign(1, t0);
  mark_[t0] = 2 * round_;  // even: in conflict; odd: tested and not
  boundary_.clear();
  const bool walls = !kept_.empty();
  for (size_t k = 0; k < cavity_.size(); ++k) {
    const uint32_t t = cavity_[k];
    for (uint32_t e = 0; e < 3; ++e) {
      const uint32_t nb = t_[t].n[e];
      if (mark_[nb] == 2 * round_) continue;
      if (mark_[nb] != 2 * round_ + 1) {
        const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3];
        const bool wall = walls && u != kInfiniteVertex && w != kInfiniteVertex && kept(u, w);
        if (!wall && conflict(nb, q)) {
          mark_[nb] = 2 * round_;
          cavity_.push_back(nb);
          continue;
        }
        if (!wall) mark_[nb] = 2 * round_ + 1;
      }
      boundary_.push_back({t, e});
    }
  }
}

std::vector<std::array<uint32_t, 2>> Triangulation2d::cavity_boundary() const {
  std::vector<std::array<uint32_t, 2>> edges;
  for (const auto& [t, e] : boundary_)
    edges.push_back({t_[t].v[(e + 1) % 3], t_[t].v[(e + 2) % 3]});
  return edges;
}

const std::vector<uint32_t>& Triangulation2d::fill_cavity(uint32_t i) {
  // A new triangle (u, w, i) on every boundary edge u -> w, joined to the triangle outside
  // it and, around i, to the new ones before and after it.
  created_.clear();
  for (const auto& [t, e] : boundary_) {
    const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3], outside = t_[t].n[e];
    const uint32_t nt = make(u, w, i);
    inside_[nt] = inside_[t];
    t_[nt].n[2] = outside;
    for (uint32_t& back : t_[outside].n)
      if (back == t) back = nt;
    created_.push_back(nt);
  }
  // Around i the new triangles form one fan: (u, w, i) is followed by the one starting at w.
  // A cavity has a handful, so a search among them beats any lookup by vertex out of cache.
  for (uint32_t nt : created_) {
    const uint32_t u = t_[nt].v[0], w = t_[nt].v[1];
    for (uint32_t other : created_) {
      if (t_[other].v[0] == w) t_[nt].n[0] = other;  // edge (w, i)
      if (t_[other].v[1] == u) t_[nt].n[1] = other;  // edge (i, u)
    }
  }
  for (uint32_t t : cavity_) release(t);
  hint_ = created_.back();
  return created_;
}

void Triangulation2d::relink(uint32_t neighbour, uint32_t from, uint32_t replacement) {
  for (uint32_t& back : t_[neighbour].n)
    if (back == from) back = replacement;
}

std::vector<uint32_t> Triangulation2d::split_edge(uint32_t a, uint32_t b, uint32_t i) {
  // t1 = (a, b, c) and t2 = (b, a, d) become (a, i, c), (i, b, c), (b, i, d) and (i, a, d);
  // c or d may be the vertex at infinity, which splits a ghost in two ghosts.
  const uint32_t t1 = triangle_with_edge(a, b), t2 = triangle_with_edge(b, a);
  const int ka = corner(t1, a), kb = corner(t2, b);
  const uint32_t c = t_[t1].v[(ka + 2) % 3], d = t_[t2].v[(kb + 2) % 3];
  const uint32_t across_bc = t_[t1].n[ka], across_ca = t_[t1].n[(ka + 1) % 3];
  const uint32_t across_ad = t_[t2].n[kb], across_db = t_[t2].n[(kb + 1) % 3];
  const uint32_t A = make(a, i, c), B = make(i, b, c), C = make(b, i, d), D = make(i, a, d);
  t_[A].n[0] = B, t_[A].n[1] = across_ca, t_[A].n[2] = D;
  t_[B].n[0] = across_bc, t_[B].n[1] = A, t_[B].n[2] = C;
  t_[C].n[0] = D, t_[C].n[1] = across_db, t_[C].n[2] = B;
  t_[D].n[0] = across_ad, t_[D].n[1] = C, t_[D].n[2] = A;
  relink(across_ca, t1, A), relink(across_bc, t1, B);
  relink(across_db, t2, C), relink(across_ad, t2, D);
  inside_[A] = inside_[B] = inside_[t1];
  inside_[C] = inside_[D] = inside_[t2];
  release(t1), release(t2);
  for (uint32_t t : {A, B, C, D}) legalize(t, i);
  hint_ = at_vertex_[i];
  return triangles_at(i);
}

void Triangulation2d::legalize(uint32_t t, uint32_t i) {
  const int k = corner(t, i);
  const uint32_t u = t_[t].v[(k + 1) % 3], w = t_[t].v[(k + 2) % 3], nb = t_[t].n[k];
  if (u == kInfiniteVertex || w == kInfiniteVertex || ghost(nb) || kept(u, w)) return;
  int m = 0;
  while (t_[nb].v[m] == u || t_[nb].v[m] == w) ++m;
  const uint32_t e = t_[nb].v[m];
  const Vec2 &pi = p_[i], &pu = p_[u], &pw = p_[w], &pe = p_[e];
  // Only a convex quadrilateral flips (near a rounding-level sliver, the circle test alone
  // could ask for a flip that inverts a triangle).
  if (incircle(pi, pu, pw, pe) <= 0 || orient2d(pi, pu, pe) <= 0 || orient2d(pi, pe, pw) <= 0)
    return;
  // t = (i, u, w) and nb = (w, u, e) become t = (i, u, e) and nb = (i, e, w).
  const uint32_t across_wi = t_[t].n[(k + 1) % 3], across_iu = t_[t].n[(k + 2) % 3];
  const uint32_t across_ue = t_[nb].n[(m + 1) % 3], across_ew = t_[nb].n[(m + 2) % 3];
  t_[t] = {{i, u, e}, {across_ue, nb, across_iu}};
  t_[nb] = {{i, e, w}, {across_ew, across_wi, t}};
  relink(across_ue, nb, t);
  relink(across_wi, t, nb);
  at_vertex_[i] = at_vertex_[u] = at_vertex_[e] = t;
  at_vertex_[w] = nb;
  legalize(t, i);
  legalize(nb, i);
}

uint32_t Triangulation2d::peel(uint32_t a, uint32_t b) {
  // t = (a, b, c) and its ghost g = (b, a, inf) become the ghosts (c, a, inf) and (b, c, inf).
  const uint32_t t = triangle_with_edge(a, b), g = triangle_with_edge(b, a);
  const int k = corner(t, a);
  const uint32_t c = t_[t].v[(k + 2) % 3];
  const uint32_t across_bc = t_[t].n[k], across_ca = t_[t].n[(k + 1) % 3];
  const int j = corner(g, b);
  const uint32_t ghost_before = t_[g].n[j], ghost_after = t_[g].n[(j + 1) % 3];
  t_[g] = {{c, a, kInfiniteVertex}, {ghost_before, t, across_ca}};
  t_[t] = {{b, c, kInfiniteVertex}, {g, ghost_after, across_bc}};
  relink(across_ca, t, g);
  relink(ghost_after, g, t);
  at_vertex_[a] = at_vertex_[c] = g;
  at_vertex_[b] = t;
  inside_[t] = inside_[g] = 0;
  return c;
}

std::vector<uint32_t> Triangulation2d::triangles_at(uint32_t v) const {
  std::vector<uint32_t> fan;
  const uint32_t first = at_vertex_[v];
  uint32_t t = first;
  do {
    fan.push_back(t);
    t = t_[t].n[(corner(t, v) + 2) % 3];
  } while (t != first && fan.size() <= t_.size());
  return fan;
}

uint32_t Triangulation2d::insert(uint32_t i) {
  const Vec2& q = p_[i];
  const uint32_t t0 = locate(q);
  for (uint32_t v : t_[t0].v)
    if (v != kInfiniteVertex && p_[v] == q) return v;
  find_cavity(t0, q);
  fill_cavity(i);
  return i;
}

uint32_t Triangulation2d::triangle_with_edge(uint32_t a, uint32_t b) const {
  const uint32_t first = at_vertex_[a];
  uint32_t t = first;
  size_t steps = 0;
  do {
    // A fan that does not close is a broken triangulation: an error, never a hang.
    if (++steps > t_.size())
      throw Error("the triangulation around point " + std::to_string(a) +
                  " is broken (an internal error: please report the input)");
    const Triangle& x = t_[t];
    int i = 0;
    while (x.v[i] != a) ++i;
    if (x.v[(i + 1) % 3] == b) return t;
    t = x.n[(i + 2) % 3];  // on around a, across its edge a -> next
  } while (t != first);
  return kNone;
}

void Triangulation2d::insert_constraint(uint32_t a, uint32_t b) {
  while (a != b) {
    // Around a: the triangle whose far edge the segment crosses, or an edge along it.
    uint32_t t = at_vertex_[a], first = t, next_vertex = kNone;
    uint32_t left = kNone, right = kNone;
    do {
      const Triangle& x = t_[t];
      int i = 0;
      while (x.v[i] != a) ++i;
      const uint32_t u = x.v[(i + 1) % 3], w = x.v[(i + 2) % 3];
      if (u != kInfiniteVertex && w != kInfiniteVertex) {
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
      keep(a, next_vertex);
      a = next_vertex;
      continue;
    }
    if (left == kNone) throw Error("constrained Delaunay: lost the segment's way");
    // Walk through the triangles the segment crosses, collecting both sides' chains.
    std::vector<uint32_t> removed{t}, left_chain{left}, right_chain{right};
    uint32_t stop = kNone;
    for (;;) {
      if (kept(left, right))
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
    keep(a, end);
    a = end;
  }
}

// Replaces the removed triangles by the constrained Delaunay triangulations of the polygon
// a, left chain, end (left of the segment) and end, right chain reversed, a (right of it).
void Triangulation2d::retriangulate(const std::vector<uint32_t>& removed, uint32_t a, uint32_t end,
                                    const std::vector<uint32_t>& left_chain,
                                    const std::vector<uint32_t>& right_chain) {
  // The triangles outside the removed ones, by the directed edge they share with them.
  std::unordered_map<uint64_t, uint32_t> outside;
  std::unordered_set<uint32_t> gone(removed.begin(), removed.end());
  for (uint32_t t : removed)
    for (int e = 0; e < 3; ++e)
      if (!gone.count(t_[t].n[e]))
        outside[directed(t_[t].v[(e + 1) % 3], t_[t].v[(e + 2) % 3])] = t_[t].n[e];
  for (uint32_t t : removed) release(t);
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

// The constrained Delaunay triangulation of the pseudo-polygon on edge u -> w with the chain
// of vertices left of it (in order from u's side): the chain vertex whose circle with u, w
// holds no other, then both sides of it (Anglada 1997).
void Triangulation2d::fill(uint32_t u, uint32_t w, const std::vector<uint32_t>& chain,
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

void Triangulation2d::mark_inside(bool inside_only) {
  for (uint32_t t = 0; t < t_.size(); ++t) inside_[t] = !dead_[t] && !ghost(t);
  if (!inside_only) return;
  // Fewest kept edges crossed from outside (a 0-1 breadth-first search); odd is inside.
  std::vector<int> depth(t_.size(), -1);
  std::deque<uint32_t> queue;
  for (uint32_t t = 0; t < t_.size(); ++t)
    if (!dead_[t] && ghost(t)) depth[t] = 0, queue.push_back(t);
  while (!queue.empty()) {
    const uint32_t t = queue.front();
    queue.pop_front();
    for (int e = 0; e < 3; ++e) {
      const uint32_t g = t_[t].n[e];
      const uint32_t u = t_[t].v[(e + 1) % 3], w = t_[t].v[(e + 2) % 3];
      const bool wall = u != kInfiniteVertex && w != kInfiniteVertex && kept(u, w);
      const int d = depth[t] + (wall ? 1 : 0);
      if (depth[g] >= 0 && depth[g] <= d) continue;
      depth[g] = d;
      wall ? queue.push_back(g) : queue.push_front(g);
    }
  }
  for (uint32_t t = 0; t < t_.size(); ++t) inside_[t] = inside_[t] && depth[t] % 2 == 1;
}

std::vector<std::array<uint32_t, 2>> Triangulation2d::kept_edges() const {
  std::vector<uint64_t> keys(kept_.begin(), kept_.end());
  std::sort(keys.begin(), keys.end());  // the set's order differs between standard libraries
  std::vector<std::array<uint32_t, 2>> edges;
  for (uint64_t k : keys) edges.push_back({uint32_t(k >> 32), uint32_t(k)});
  return edges;
}

std::vector<std::array<uint32_t, 3>> Triangulation2d::inside_triangles() const {
  std::vector<std::array<uint32_t, 3>> out;
  for (uint32_t t = 0; t < t_.size(); ++t)
    if (!dead_[t] && inside_[t]) out.push_back({t_[t].v[0], t_[t].v[1], t_[t].v[2]});
  return out;
}

}  // namespace polylab
