#include "core/delaunay/delaunay_3d.h"

#include <algorithm>
#include <numeric>

#include "core/delaunay/insertion_order.h"
#include "core/geometry/morton.h"
#include "core/geometry/predicates.h"
#include "core/geometry/random.h"

namespace polylab {

namespace {

// Biased randomized insertion order, rounds sorted along a Morton curve.
std::vector<uint32_t> insertion_order(const std::vector<Vec3>& p) {
  const std::vector<uint64_t> keys = morton_keys(p);
  return biased_randomized_order(keys, 54321);
}

struct Tetrahedron {
  uint32_t v[4];
  uint32_t n[4];  // across the face opposite v[i]
};

class Tetrahedralization {
 public:
  explicit Tetrahedralization(const std::vector<Vec3>& p) : p_(p) {}

  bool ghost(uint32_t t) const {
    for (uint32_t v : t_[t].v)
      if (v == kInfiniteVertex) return true;
    return false;
  }

  // The first tetrahedron, of four points not in one plane, and its four ghosts.
  /// Room for the tetrahedra of n points in general position (about 6.7 per point).
  void reserve(size_t n) {
    const size_t tetrahedra = 7 * n + 64;
    t_.reserve(tetrahedra);
    mark_.reserve(tetrahedra);
    dead_.reserve(tetrahedra);
  }

  void start(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    if (orient3d(p_[a], p_[b], p_[c], p_[d]) < 0) std::swap(a, b);
    const uint32_t f = make(a, b, c, d);
    faces_.clear();
    for (int i = 0; i < 4; ++i) {
      const auto o = face_opposite(i);
      // Seen from outside, the ghost has the face turned the other way, infinity below it.
      faces_.push_back({{t_[f].v[o[0]], t_[f].v[o[2]], t_[f].v[o[1]]}, f, uint32_t(i)});
    }
    fan(kInfiniteVertex);
  }

  // A tetrahedron containing q, or a ghost whose hull face q lies beyond, by a visibility
  // walk.
  uint32_t locate(const Vec3& q) {
    uint32_t t = hint_;
    if (ghost(t)) t = t_[t].n[infinite_corner(t)];
    for (;;) {
      if (ghost(t)) return t;
      const uint32_t first = uint32_t(walk_random_.below(4));
      bool moved = false;
      for (uint32_t k = 0; k < 4 && !moved; ++k) {
        const int i = int((first + k) % 4);
        const auto o = face_opposite(i);
        const Tetrahedron& x = t_[t];
        if (orient3d(p_[x.v[o[0]]], p_[x.v[o[1]]], p_[x.v[o[2]]], q) < 0) {
          t = x.n[i];
          moved = true;
        }
      }
      if (!moved) return t;
    }
  }

  // Inserts point i; returns i, or the point already at its place.
  uint32_t insert(uint32_t i) {
    const Vec3& q = p_[i];
    const uint32_t t0 = locate(q);
    for (uint32_t v : t_[t0].v)
      if (v != kInfiniteVertex && p_[v] == q) return v;
    ++round_;
    cavity_.assign(1, t0);
    mark_[t0] = 2 * round_;  // even: in conflict; odd: tested and not
    faces_.clear();
    for (size_t k = 0; k < cavity_.size(); ++k) {
      const uint32_t t = cavity_[k];
      for (int e = 0; e < 4; ++e) {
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
        const auto o = face_opposite(e);
        faces_.push_back({{t_[t].v[o[0]], t_[t].v[o[1]], t_[t].v[o[2]]}, nb, kNone});
      }
    }
    for (uint32_t t : cavity_) release(t);
    fan(i);
    return i;
  }

  Delaunay3d finite() const {
    Delaunay3d out;
    std::vector<uint32_t> index(t_.size(), kNone);
    for (uint32_t t = 0; t < t_.size(); ++t)
      if (!dead_[t] && !ghost(t)) {
        index[t] = uint32_t(out.tetrahedra.size());
        out.tetrahedra.push_back({t_[t].v[0], t_[t].v[1], t_[t].v[2], t_[t].v[3]});
      }
    for (uint32_t t = 0; t < t_.size(); ++t)
      if (index[t] != kNone) {
        std::array<uint32_t, 4> n;
        for (int i = 0; i < 4; ++i)
          n[i] = index[t_[t].n[i]] == kNone ? Delaunay3d::kHull : index[t_[t].n[i]];
        out.neighbours.push_back(n);
      }
    return out;
  }

 private:
  struct Face {
    uint32_t v[3];  // apex below
    uint32_t outside;
    uint32_t outside_face;  // the face of `outside` it is, or kNone to find
  };

  int infinite_corner(uint32_t t) const {
    int i = 0;
    while (t_[t].v[i] != kInfiniteVertex) ++i;
    return i;
  }

  // Whether q lies in t's open circumsphere; for a ghost, strictly beyond its hull face, or in
  // its plane and inside its circumcircle (there the sphere through it and any point off it).
  bool conflict(uint32_t t, const Vec3& q) const {
    const Tetrahedron& x = t_[t];
    if (!ghost(t)) return insphere(p_[x.v[0]], p_[x.v[1]], p_[x.v[2]], p_[x.v[3]], q) > 0;
    const int i = infinite_corner(t);
    const auto o = face_opposite(i);
    const Vec3 &a = p_[x.v[o[0]]], &b = p_[x.v[o[1]]], &c = p_[x.v[o[2]]];
    const int side = orient3d(a, b, c, q);
    if (side != 0) return side > 0;
    // The finite tetrahedron behind the face has a corner off its plane, above it.
    const Tetrahedron& y = t_[x.n[i]];
    uint32_t off = kNone;
    for (uint32_t v : y.v)
      if (v != x.v[o[0]] && v != x.v[o[1]] && v != x.v[o[2]]) off = v;
    // (a, c, b, off) is positive: off is below the face turned round.
    return insphere(a, c, b, p_[off], q) > 0;
  }

  uint32_t make(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    uint32_t t;
    if (!free_.empty()) {
      t = free_.back();
      free_.pop_back();
    } else {
      t = uint32_t(t_.size());
      t_.emplace_back();
      mark_.push_back(0);
      dead_.push_back(0);
    }
    t_[t] = {{a, b, c, d}, {kNone, kNone, kNone, kNone}};
    dead_[t] = 0;
    return t;
  }

  void release(uint32_t t) {
    dead_[t] = 1;
    free_.push_back(t);
  }

  // A tetrahedron (face, apex) on every face collected, joined to the one outside the face
  // and to each other across the faces through the apex (matched by their edge).
  void fan(uint32_t apex) {
    made_.clear();
    edges_.clear();
    for (const Face& f : faces_) {
      const uint32_t t = make(f.v[0], f.v[1], f.v[2], apex);
      t_[t].n[3] = f.outside;
      if (f.outside_face != kNone) {
        t_[f.outside].n[f.outside_face] = t;
      } else {
        // The outside tetrahedron's corner not on the face is the one its neighbour there is.
        for (int k = 0; k < 4; ++k) {
          const uint32_t v = t_[f.outside].v[k];
          if (v != f.v[0] && v != f.v[1] && v != f.v[2]) t_[f.outside].n[k] = t;
        }
      }
      made_.push_back(t);
      // The face opposite corner k (k < 3) holds the apex and the edge of the other two.
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t u = f.v[(k + 1) % 3], w = f.v[(k + 2) % 3];
        edges_.push_back({std::min(u, w) | uint64_t(std::max(u, w)) << 32, t, k});
      }
    }
    // Each edge of the cavity's boundary is in two new tetrahedra: the first one seen waits in
    // a small open-addressed table until the second comes (Knuth's linear probing).
    size_t size = 16;
    while (size < 2 * edges_.size()) size *= 2;
    waiting_.assign(size, kNone);
    for (uint32_t e = 0; e < edges_.size(); ++e) {
      const uint64_t key = edges_[e].key;
      size_t h = size_t((key * 0x9E3779B97F4A7C15ull) >> 40) & (size - 1);
      while (waiting_[h] != kNone && edges_[waiting_[h]].key != key) h = (h + 1) & (size - 1);
      if (waiting_[h] == kNone) {
        waiting_[h] = e;
        continue;
      }
      const EdgeSlot &x = edges_[waiting_[h]], &y = edges_[e];
      t_[x.t].n[x.corner] = y.t;
      t_[y.t].n[y.corner] = x.t;  // an edge comes twice only: the slot may stay
    }
    hint_ = made_.back();
  }

  struct EdgeSlot {
    uint64_t key;
    uint32_t t, corner;
  };

  const std::vector<Vec3>& p_;
  std::vector<Tetrahedron> t_;
  std::vector<uint8_t> dead_;
  std::vector<uint32_t> free_, cavity_, made_;
  std::vector<Face> faces_;
  std::vector<EdgeSlot> edges_;
  std::vector<uint32_t> waiting_;
  std::vector<uint64_t> mark_;
  uint64_t round_ = 0;
  uint32_t hint_ = 0;
  Random walk_random_{77};
};

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Exactly when all three projections to the coordinate planes are.
  return orient2d({a.x(), a.y()}, {b.x(), b.y()}, {c.x(), c.y()}) == 0 &&
         orient2d({a.y(), a.z()}, {b.y(), b.z()}, {c.y(), c.z()}) == 0 &&
         orient2d({a.z(), a.x()}, {b.z(), b.x()}, {c.z(), c.x()}) == 0;
}

}  // namespace

Delaunay3d delaunay_3d(const std::vector<Vec3>& points, Progress& progress) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not a number");
  if (points.size() < 4)
    throw InputError("a tetrahedralization needs at least 4 points; there are " +
                     std::to_string(points.size()));
  const std::vector<uint32_t> order = insertion_order(points);
  const Vec3& first = points[order[0]];
  size_t second = 1;
  while (second < order.size() && points[order[second]] == first) ++second;
  if (second == order.size()) throw InputError("all the points are at one place");
  size_t third = second + 1;
  while (third < order.size() && collinear(first, points[order[second]], points[order[third]]))
    ++third;
  if (third == order.size()) throw InputError("all the points lie on one line");
  size_t fourth = third + 1;
  while (fourth < order.size() &&
         orient3d(first, points[order[second]], points[order[third]], points[order[fourth]]) == 0)
    ++fourth;
  if (fourth == order.size())
    throw InputError("all the points lie in one plane: there is no tetrahedron to make");
  // The points in their order of insertion, so that points near in space are near in memory
  // too; numbered back to the caller's indices at the end.
  std::vector<Vec3> sorted(points.size());
  for (size_t k = 0; k < order.size(); ++k) sorted[k] = points[order[k]];
  Tetrahedralization tet(sorted);
  tet.reserve(sorted.size());
  tet.start(0, uint32_t(second), uint32_t(third), uint32_t(fourth));
  size_t duplicates = second - 1;
  for (uint32_t k = uint32_t(second) + 1; k < order.size(); ++k) {
    if (k == third || k == fourth) continue;
    if (k % 4096 == 0) progress.step(double(k) / double(order.size()), "inserting points");
    duplicates += tet.insert(k) != k;
  }
  Delaunay3d out = tet.finite();
  for (auto& t : out.tetrahedra)
    for (uint32_t& v : t) v = order[v];
  out.duplicates = duplicates;
  return out;
}

}  // namespace polylab
