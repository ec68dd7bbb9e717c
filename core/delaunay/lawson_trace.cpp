#include "core/delaunay/lawson_trace.h"

#include <unordered_map>

#include "core/geometry/predicates.h"

namespace polylab {

namespace {

using Triangle = std::array<uint32_t, 3>;

bool is_ghost(const Triangle& t) {
  return t[0] == kInfiniteVertex || t[1] == kInfiniteVertex || t[2] == kInfiniteVertex;
}

// Triangles found by their directed edges: the one across u -> w is the one holding w -> u. A
// hash map instead of neighbour links keeps every split and flip a few lines; the sets this is
// for are small.
class Triangles {
 public:
  explicit Triangles(const std::vector<Vec2>& p) : p_(p) {}

  uint32_t make(uint32_t a, uint32_t b, uint32_t c) {
    const uint32_t t = uint32_t(t_.size());
    t_.push_back({a, b, c});
    alive_.push_back(1);
    for (int k = 0; k < 3; ++k) by_edge_[key(t_[t][k], t_[t][(k + 1) % 3])] = t;
    if (!is_ghost(t_[t])) hint_ = t;
    return t;
  }
  void kill(uint32_t t) {
    alive_[t] = 0;
    for (int k = 0; k < 3; ++k) {
      const auto it = by_edge_.find(key(t_[t][k], t_[t][(k + 1) % 3]));
      if (it != by_edge_.end() && it->second == t) by_edge_.erase(it);
    }
  }
  const Triangle& operator[](uint32_t t) const { return t_[t]; }
  /// The triangle holding the directed edge u -> w.
  uint32_t with_edge(uint32_t u, uint32_t w) const { return by_edge_.at(key(u, w)); }
  /// The corner of t that is neither u nor w.
  uint32_t apex(uint32_t t, uint32_t u, uint32_t w) const {
    for (uint32_t v : t_[t])
      if (v != u && v != w) return v;
    return kInfiniteVertex;
  }

  /// A finite triangle holding q (on its boundary perhaps), or a ghost whose hull edge q lies
  /// strictly beyond, by a visibility walk from the last triangle made (ch. 12). The walk ends
  /// on a Delaunay triangulation (Edelsbrunner 1990), which this is between insertions.
  uint32_t locate(const Vec2& q) const {
    uint32_t t = hint_;
    for (size_t steps = 0; steps <= 4 * t_.size(); ++steps) {
      const Triangle& x = t_[t];
      bool moved = false;
      for (int k = 0; k < 3 && !moved; ++k) {
        const uint32_t u = x[k], w = x[(k + 1) % 3];
        if (orient2d(p_[u], p_[w], q) < 0) {
          t = with_edge(w, u);
          moved = true;
        }
      }
      if (!moved || is_ghost(t_[t])) return t;
    }
    return scan(q);  // not reached on a Delaunay triangulation
  }

  /// What locate finds, by looking at every triangle.
  uint32_t scan(const Vec2& q) const {
    for (uint32_t t = 0; t < t_.size(); ++t) {
      if (!alive_[t]) continue;
      const Triangle& x = t_[t];
      int inside = 0;
      for (int k = 0; k < 3; ++k) {
        const uint32_t u = x[k], w = x[(k + 1) % 3];
        if (u == kInfiniteVertex || w == kInfiniteVertex)
          ++inside;
        else
          inside += orient2d(p_[u], p_[w], q) >= (is_ghost(x) ? 1 : 0);
      }
      if (inside == 3) return t;
    }
    throw Error("the Lawson trace lost a point");
  }

  std::vector<Triangle> finite() const {
    std::vector<Triangle> out;
    for (size_t t = 0; t < t_.size(); ++t)
      if (alive_[t] && !is_ghost(t_[t])) out.push_back(t_[t]);
    return out;
  }

 private:
  static uint64_t key(uint32_t u, uint32_t w) { return uint64_t(u) << 32 | w; }
  const std::vector<Vec2>& p_;
  std::vector<Triangle> t_;
  std::vector<uint8_t> alive_;
  std::unordered_map<uint64_t, uint32_t> by_edge_;
  uint32_t hint_ = 0;
};

}  // namespace

LawsonTrace lawson_trace(const std::vector<Vec2>& p, size_t upto) {
  LawsonTrace out;
  // The first triangle: point 0, the first point elsewhere, the first point off their line.
  uint32_t a = 0, b = 1;
  while (b < p.size() && p[b] == p[a]) ++b;
  uint32_t c = b + 1;
  while (c < p.size() && orient2d(p[a], p[b], p[c]) == 0) ++c;
  if (c >= p.size()) return out;
  if (orient2d(p[a], p[b], p[c]) < 0) std::swap(b, c);
  Triangles tri(p);
  tri.make(b, a, kInfiniteVertex);
  tri.make(c, b, kInfiniteVertex);
  tri.make(a, c, kInfiniteVertex);
  tri.make(a, b, c);
  std::vector<uint32_t> inserted{a, b, c};
  if (b > c) std::swap(b, c);  // the skip below goes by index

  bool taken = false;
  auto record = [&](const LawsonEvent& e) {
    if (!taken && out.events.size() == upto) {
      out.triangles = tri.finite();
      out.inserted = inserted;
      taken = true;
    }
    out.events.push_back(e);
  };

  std::vector<std::array<uint32_t, 2>> pending;  // edges x -> y of triangles (x, y, q)
  for (uint32_t q = 1; q < p.size(); ++q) {
    if (q == b || q == c) continue;
    const uint32_t t = tri.locate(p[q]);
    const Triangle x = tri[t];
    uint32_t same = kInfiniteVertex;
    for (uint32_t v : x)
      if (v != kInfiniteVertex && p[v] == p[q]) same = v;
    if (same != kInfiniteVertex) {
      record({LawsonEvent::kDuplicate, q, x, {same, same}});
      continue;
    }
    int on_edge = -1;
    if (!is_ghost(x))
      for (int k = 0; k < 3; ++k)
        if (orient2d(p[x[k]], p[x[(k + 1) % 3]], p[q]) == 0) on_edge = k;
    pending.clear();
    if (on_edge < 0) {
      record({LawsonEvent::kInsert, q, x, {}});
      tri.kill(t);
      for (int k = 0; k < 3; ++k) {
        tri.make(x[k], x[(k + 1) % 3], q);
        pending.push_back({x[k], x[(k + 1) % 3]});
      }
    } else {
      // q on u -> w, between (u, w, s) and (w, u, r); either may be a ghost.
      const uint32_t u = x[on_edge], w = x[(on_edge + 1) % 3], s = x[(on_edge + 2) % 3];
      const uint32_t other = tri.with_edge(w, u), r = tri.apex(other, w, u);
      record({LawsonEvent::kSplitEdge, q, x, {u, w}});
      tri.kill(t);
      tri.kill(other);
      for (const auto& [e0, e1] : {std::array{s, u}, {w, s}, {r, w}, {u, r}}) {
        tri.make(e0, e1, q);
        pending.push_back({e0, e1});
      }
    }
    inserted.push_back(q);
    // Lawson's flips: an edge opposite q is illegal if the corner across it lies in the
    // circumcircle of its triangle with q; for a ghost, beyond the hull edge the flip would
    // make.
    while (!pending.empty()) {
      const auto [e0, e1] = pending.back();
      pending.pop_back();
      const uint32_t near = tri.with_edge(e0, e1), across = tri.with_edge(e1, e0);
      const uint32_t z = tri.apex(across, e1, e0);
      bool illegal;
      if (z == kInfiniteVertex)
        illegal = false;
      else if (e0 == kInfiniteVertex)
        illegal = orient2d(p[z], p[e1], p[q]) > 0;
      else if (e1 == kInfiniteVertex)
        illegal = orient2d(p[e0], p[z], p[q]) > 0;
      else
        illegal = incircle(p[e0], p[e1], p[q], p[z]) > 0;
      if (!illegal) continue;
      record({LawsonEvent::kFlip, z, {e0, e1, q}, {e0, e1}});
      tri.kill(near);
      tri.kill(across);
      tri.make(e0, z, q);
      tri.make(z, e1, q);
      pending.push_back({e0, z});
      pending.push_back({z, e1});
    }
  }
  if (!taken) {
    out.triangles = tri.finite();
    out.inserted = inserted;
  }
  return out;
}

}  // namespace polylab
