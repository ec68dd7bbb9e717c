// The triangle structure behind the 2D Delaunay operations (internal to core/delaunay): each
// triangle knows its three neighbours, and the outside of the hull is closed by ghost
// triangles on a vertex at infinity, so points outside the hull need no enclosing triangle
// (Bærentzen et al. 2012, ch. 14). Points go in by Bowyer–Watson cavities (Bowyer 1981, Watson
// 1981) that do not cross kept edges, so inserting into a constrained triangulation keeps it
// constrained Delaunay; segments go in by cavity retriangulation (Anglada 1997). Every
// decision is an exact predicate.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "core/delaunay/delaunay_2d.h"

namespace polylab {

class Triangulation2d {
 public:
  explicit Triangulation2d(std::vector<Vec2> points) : p_(std::move(points)) {}

  const std::vector<Vec2>& points() const { return p_; }
  /// A new point, not yet inserted; returns its index.
  uint32_t add_point(const Vec2& q) {
    p_.push_back(q);
    if (!at_vertex_.empty()) at_vertex_.push_back(kNone);
    return uint32_t(p_.size() - 1);
  }

  /// Room for the triangles of a triangulation of n points.
  void reserve(size_t n);
  /// Renames vertex k to index[k] everywhere, the points becoming `points` (with
  /// points[index[k]] the old point k); before any edge is kept.
  void renumber(const std::vector<uint32_t>& index, std::vector<Vec2> points);
  /// The first triangle, of three points not on one line.
  void start(uint32_t a, uint32_t b, uint32_t c);
  /// Inserts point i; returns i, or the point already at its place.
  uint32_t insert(uint32_t i);
  /// From now on keeps a live triangle at every vertex, which walking around a vertex needs
  /// (the point insertions do without it).
  void track_vertices();
  /// Makes a -> b an edge and keeps it; a vertex on the segment splits it. InputError if it
  /// crosses a kept edge.
  void insert_constraint(uint32_t a, uint32_t b);

  // Triangles, by index; a free one is not alive.
  size_t size() const { return t_.size(); }
  bool alive(uint32_t t) const { return !dead_[t]; }
  bool ghost(uint32_t t) const {
    const Triangle& x = t_[t];
    return x.v[0] == kInfiniteVertex || x.v[1] == kInfiniteVertex || x.v[2] == kInfiniteVertex;
  }
  /// Counter-clockwise corners; neighbour(t, i) is across the edge opposite corner i.
  uint32_t vertex(uint32_t t, int i) const { return t_[t].v[i]; }
  /// Where vertex v (or kInfiniteVertex) is among t's corners; t must have it.
  int corner(uint32_t t, uint32_t v) const {
    int k = 0;
    while (t_[t].v[k] != v) ++k;
    return k;
  }
  uint32_t neighbour(uint32_t t, int i) const { return t_[t].n[i]; }
  /// The live triangle whose counter-clockwise boundary runs a -> b, or kNone (vertices
  /// tracked).
  uint32_t triangle_with_edge(uint32_t a, uint32_t b) const;

  /// A triangle containing q, or q's ghost if q is outside the hull, by a visibility walk
  /// (ch. 12) from `from`, or from the last triangle made.
  uint32_t locate(const Vec2& q, uint32_t from = kNone);
  /// The triangles in conflict with q (whose open circumcircle holds it) reachable from t0
  /// without crossing a kept edge, and the edges around them; nothing changes yet.
  void find_cavity(uint32_t t0, const Vec2& q);
  /// Puts point i on edge a -> b (on it but for rounding), the triangles on its two sides
  /// becoming two each, then flips the edges facing i that are not kept until the triangles
  /// around it are Delaunay (Lawson 1977). A cavity would not do: rounding puts i a little off
  /// the edge, and beyond a nearly collinear border the cavity's boundary edges no longer all
  /// face it, so triangles would invert. Returns the triangles around i.
  std::vector<uint32_t> split_edge(uint32_t a, uint32_t b, uint32_t i);
  /// Takes the triangle inside the hull edge a -> b out of the triangulation, its third vertex
  /// c joining the hull between a and b (two ghosts replace the triangle and the ghost beyond
  /// it); returns c. For a sliver, c on a -> b but for rounding: the hull is then concave at c
  /// by as much (vertices tracked).
  uint32_t peel(uint32_t a, uint32_t b);
  /// The live triangles around vertex v, ghosts among them (vertices tracked).
  std::vector<uint32_t> triangles_at(uint32_t v) const;
  /// The edges around the last cavity found, counter-clockwise seen from inside.
  std::vector<std::array<uint32_t, 2>> cavity_boundary() const;
  /// Replaces the last cavity found by triangles joining its boundary to point i; returns them.
  /// Each new triangle is inside if the one it replaced at its boundary edge was.
  const std::vector<uint32_t>& fill_cavity(uint32_t i);

  static uint64_t key(uint32_t u, uint32_t w) {
    return u < w ? (uint64_t(u) << 32 | w) : (uint64_t(w) << 32 | u);
  }
  bool kept(uint32_t u, uint32_t w) const { return kept_.count(key(u, w)) > 0; }
  void keep(uint32_t u, uint32_t w) { kept_.insert(key(u, w)); }
  void unkeep(uint32_t u, uint32_t w) { kept_.erase(key(u, w)); }
  /// The kept edges, lower index first, in order.
  std::vector<std::array<uint32_t, 2>> kept_edges() const;

  /// Marks the triangles of the domain: with `inside_only` those inside the kept edges (an
  /// odd number of them away from the outside of the hull, so holes stay holes), else every
  /// finite one.
  void mark_inside(bool inside_only);
  bool inside(uint32_t t) const { return inside_[t] != 0; }
  /// The live triangles of the domain.
  std::vector<std::array<uint32_t, 3>> inside_triangles() const;

 private:
  struct Triangle {
    uint32_t v[3];
    uint32_t n[3];  // across the edge opposite v[i]
  };
  struct Edge {
    uint32_t triangle, index;
  };

  uint32_t make(uint32_t a, uint32_t b, uint32_t c);
  // Where a triangle's neighbour across one of its edges points back to it, points to
  // `replacement` instead.
  void relink(uint32_t neighbour, uint32_t from, uint32_t replacement);
  // Flips the edge of t facing its corner i while that makes it Delaunay, recursively.
  void legalize(uint32_t t, uint32_t i);
  void release(uint32_t t);
  // Whether q lies in t's open circumcircle; for a ghost on the hull edge a -> b, strictly
  // beyond the edge, or on it between a and b.
  bool conflict(uint32_t t, const Vec2& q) const;
  void retriangulate(const std::vector<uint32_t>& removed, uint32_t a, uint32_t end,
                     const std::vector<uint32_t>& left_chain,
                     const std::vector<uint32_t>& right_chain);
  void fill(uint32_t u, uint32_t w, const std::vector<uint32_t>& chain,
            std::vector<uint32_t>& made);
  static uint64_t directed(uint32_t u, uint32_t w) { return uint64_t(u) << 32 | w; }

  std::vector<Vec2> p_;
  std::vector<Triangle> t_;
  std::vector<uint8_t> dead_, inside_;
  std::vector<uint32_t> free_, cavity_, created_;
  std::vector<Edge> boundary_;
  std::vector<uint64_t> mark_;
  std::vector<uint32_t> at_vertex_;  // a live triangle at each vertex, once tracked
  std::unordered_set<uint64_t> kept_;
  uint64_t round_ = 0;
  uint32_t hint_ = 0;
  uint32_t walk_state_ = 99;  // xorshift32
};

/// The (constrained) Delaunay triangulation of the points with its domain marked, and how many
/// points were duplicates (delaunay_2d.cpp).
Triangulation2d constrained_delaunay(const std::vector<Vec2>& points,
                                     const Delaunay2dParams& params, Progress& progress,
                                     size_t& duplicates);

}  // namespace polylab
