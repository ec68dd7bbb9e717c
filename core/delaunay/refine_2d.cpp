#include "core/delaunay/refine_2d.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

#include "core/delaunay/triangulation_2d.h"
#include "core/delaunay/voronoi.h"
#include "core/geometry/portable_math.h"
#include "core/geometry/predicates.h"

namespace polylab {

namespace {

double cross(const Vec2& u, const Vec2& w) {
  return u.x() * w.y() - u.y() * w.x();
}

// Whether p lies strictly inside the circle with diameter ab.
bool encroaches(const Vec2& p, const Vec2& a, const Vec2& b) {
  return (p - a).dot(p - b) < 0;
}

class Refiner {
 public:
  Refiner(Triangulation2d& tri, const Refine2dParams& params, bool hull_is_boundary)
      : tri_(tri),
        inputs_(uint32_t(tri.points().size())),
        sin_min_(portable_sin(params.min_angle * M_PI / 180)),
        max_new_points_(params.max_new_points) {
    tri_.track_vertices();
    if (hull_is_boundary) keep_flattened_hull();
    on_segment_.assign(inputs_, kNone);
    for (const auto& [a, b] : tri_.kept_edges()) {
      segment_of_[Triangulation2d::key(a, b)] = uint32_t(segments_.size());
      segments_.push_back({a, b});
      split_queue_.push_back({a, b, false});
    }
    Vec2 lo = tri_.points()[0], hi = lo;
    for (const Vec2& q : tri_.points()) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    min_length_ = kSizeFloor * (hi - lo).norm();
    double area = 0;
    for (uint32_t t = 0; t < tri_.size(); ++t)
      if (tri_.alive(t) && tri_.inside(t)) area += area_of(t);
    max_area_ = params.max_area_fraction > 0 ? params.max_area_fraction * area : 0;
    for (uint32_t t = 0; t < tri_.size(); ++t) check(t);
  }

  void run(Progress& progress) {
    for (;;) {
      if (!split_queue_.empty()) {
        const Split s = split_queue_.back();
        split_queue_.pop_back();
        if (tri_.kept(s.a, s.b) && (s.forced || encroached(s.a, s.b))) split(s.a, s.b);
        continue;
      }
      if (bad_.empty()) return;
      const Candidate c = bad_.top();
      bad_.pop();
      if (!tri_.alive(c.t) || tri_.vertex(c.t, 0) != c.v[0] || tri_.vertex(c.t, 1) != c.v[1] ||
          tri_.vertex(c.t, 2) != c.v[2])
        continue;  // replaced since it was queued
      if (new_points_.size() >= max_new_points_) {
        capped_ = true;
        return;
      }
      if (new_points_.size() % 1024 == 1023)
        progress.step(double(new_points_.size()) / double(new_points_.size() + bad_.size()),
                      "refining");
      insert_circumcentre(c.t);
    }
  }

  const std::vector<uint32_t>& new_points() const { return new_points_; }
  /// The input segment (its two input points) a new point was put on, or kNone.
  uint32_t on_segment(uint32_t i) const { return on_segment_[i]; }
  const std::array<uint32_t, 2>& segment(uint32_t s) const { return segments_[s]; }
  bool capped() const { return capped_; }
  double sin_min() const { return sin_min_; }

 private:
  struct Split {
    uint32_t a, b;
    bool forced;  // a circumcentre not inserted encroaches upon it
  };
  struct Candidate {
    double quality;  // the sine of the smallest angle
    uint32_t t;
    uint32_t v[3];
    bool operator<(const Candidate& o) const {  // the worst on top, ties by index
      return quality != o.quality ? quality > o.quality : t > o.t;
    }
  };

  const Vec2& p(uint32_t v) const { return tri_.points()[v]; }

  // Keeps the hull's edges as segments, but for slivers: points on a straight border,
  // projected onto a best-fit plane, lie on it only to rounding, and the exact hull passes
  // over some of them with a zero-area triangle between. Refinement would split that hull
  // edge within rounding of the point beneath it, and the triangles there would invert. The
  // sliver is peeled off instead, its point joining the hull, and its two inner edges become
  // the segments (a vertex on a segment splits it, as when segments are inserted).
  void keep_flattened_hull() {
    std::vector<std::array<uint32_t, 2>> edges;  // counter-clockwise in the triangle inside
    for (uint32_t t = 0; t < tri_.size(); ++t)
      if (tri_.alive(t) && tri_.ghost(t)) {
        const int i = tri_.corner(t, kInfiniteVertex);
        edges.push_back({tri_.vertex(t, (i + 2) % 3), tri_.vertex(t, (i + 1) % 3)});
      }
    while (!edges.empty()) {
      const auto [a, b] = edges.back();
      edges.pop_back();
      const uint32_t t = tri_.triangle_with_edge(a, b);
      const uint32_t c = tri_.vertex(t, (tri_.corner(t, a) + 2) % 3);
      const double length = (p(b) - p(a)).norm();
      const double along = (p(c) - p(a)).dot(p(b) - p(a)) / (length * length);
      const double off = cross(p(b) - p(a), p(c) - p(a)) / length;
      if (tri_.inside(t) && along > 0 && along < 1 && off <= kOnSegment * length) {
        tri_.peel(a, b);
        edges.push_back({a, c});
        edges.push_back({c, b});
      } else {
        tri_.keep(a, b);
      }
    }
  }
  double area_of(uint32_t t) const {
    return cross(p(tri_.vertex(t, 1)) - p(tri_.vertex(t, 0)),
                 p(tri_.vertex(t, 2)) - p(tri_.vertex(t, 0))) /
           2;
  }

  // Queues t if its smallest angle or its area is too large, unless it sits in a small input
  // angle.
  void check(uint32_t t) {
    if (!tri_.alive(t) || !tri_.inside(t)) return;
    uint32_t v[3] = {tri_.vertex(t, 0), tri_.vertex(t, 1), tri_.vertex(t, 2)};
    double length[3];  // opposite each corner
    for (int k = 0; k < 3; ++k) length[k] = (p(v[(k + 2) % 3]) - p(v[(k + 1) % 3])).norm();
    const int shortest = int(std::min_element(length, length + 3) - length);
    const double area = area_of(t);
    // sin of the smallest angle = shortest edge / (2 R), R = abc / (4 area).
    const double quality = length[shortest] * 2 * area / (length[0] * length[1] * length[2]);
    // Below the size floor is a feature of rounding (points that coincide or lie on a line but
    // for the last bits of a projection), which refinement would follow down without end.
    if (length[shortest] < min_length_) return;
    const bool skinny = quality < sin_min_;
    const bool large = max_area_ > 0 && area > max_area_;
    if (!large && (!skinny || at_small_input_angle(v[(shortest + 1) % 3], v[(shortest + 2) % 3])))
      return;
    bad_.push({quality, t, {v[0], v[1], v[2]}});
  }

  // Whether u and w lie on two segments meeting at an input vertex at less than 60°, at the
  // same distance from it: the edge between them is as short as the angle makes it.
  bool at_small_input_angle(uint32_t u, uint32_t w) const {
    const uint32_t su = on_segment_[u], sw = on_segment_[w];
    if (su == kNone || sw == kNone || su == sw) return false;
    for (uint32_t apex : segments_[su]) {
      const auto& other = segments_[sw];
      if (apex != other[0] && apex != other[1]) continue;
      const uint32_t bu = segments_[su][0] == apex ? segments_[su][1] : segments_[su][0];
      const uint32_t bw = other[0] == apex ? other[1] : other[0];
      const Vec2 du = p(bu) - p(apex), dw = p(bw) - p(apex);
      if (du.dot(dw) <= 0.5 * du.norm() * dw.norm()) return false;
      const double ru = (p(u) - p(apex)).norm(), rw = (p(w) - p(apex)).norm();
      return std::abs(ru - rw) <= 1e-6 * std::max(ru, rw);
    }
    return false;
  }

  // Whether the apex of a triangle of the domain beside segment ab lies in its diametral
  // circle (in a constrained Delaunay triangulation, any point there that sees the segment
  // makes an apex lie there too).
  bool encroached(uint32_t a, uint32_t b) const {
    for (uint32_t t : {tri_.triangle_with_edge(a, b), tri_.triangle_with_edge(b, a)}) {
      if (t == kNone || !tri_.inside(t)) continue;
      for (int k = 0; k < 3; ++k) {
        const uint32_t c = tri_.vertex(t, k);
        if (c != a && c != b && encroaches(p(c), p(a), p(b))) return true;
      }
    }
    return false;
  }

  // Where segment ab splits: at its midpoint, or, at an input vertex, at the power of two
  // from it nearest the midpoint (concentric shells), so that segments meeting at a small angle
  // are split at equal distances and do not encroach upon each other forever. False if ab is
  // too short to split in doubles, or its halves would fall below the size floor.
  bool split_point(uint32_t a, uint32_t b, Vec2& m) const {
    const Vec2 pa = p(a), pb = p(b);
    const double length = (pb - pa).norm();
    if (length < 2 * min_length_) return false;  // its halves would be below the size floor
    m = (pa + pb) / 2;
    if ((a < inputs_) != (b < inputs_)) {
      const Vec2 from = a < inputs_ ? pa : pb, to = a < inputs_ ? pb : pa;
      // The power of two in (length / 3, 2 length / 3], exactly (frexp: x = m 2^e, m in
      // [1/2, 1)).
      int exponent = 0;
      std::frexp(2 * length / 3, &exponent);
      const double shell = std::ldexp(1.0, exponent - 1);
      m = from + (to - from) * (shell / length);
    }
    // One step of iterative refinement brings m closer to the line through a and b (as
    // Shewchuk's Triangle does), which rounding left it beside.
    const Vec2 d = pb - pa, normal(-d.y(), d.x());
    const double off = cross(d, m - pa) / d.squaredNorm();
    if (std::isfinite(off)) m -= off * normal;
    return m != pa && m != pb;
  }

  void split(uint32_t a, uint32_t b) {
    Vec2 m;
    if (!split_point(a, b, m)) return;
    const uint32_t segment = segment_of_.at(Triangulation2d::key(a, b));
    const uint32_t i = tri_.add_point(m);
    on_segment_.push_back(segment);
    new_points_.push_back(i);
    tri_.unkeep(a, b);
    segment_of_.erase(Triangulation2d::key(a, b));
    for (uint32_t end : {a, b}) {
      tri_.keep(end, i);
      segment_of_[Triangulation2d::key(end, i)] = segment;
      split_queue_.push_back({std::min(end, i), std::max(end, i), false});
    }
    joined(i, tri_.split_edge(a, b, i));
  }

  // Inserts t's circumcentre, unless it lies outside the domain or encroaches upon segments,
  // which are then split instead (and t, if it is still there, tried again).
  void insert_circumcentre(uint32_t t) {
    const Vec2 c = circumcentre(p(tri_.vertex(t, 0)), p(tri_.vertex(t, 1)), p(tri_.vertex(t, 2)));
    if (!c.allFinite()) return;
    const uint32_t at = tri_.locate(c, t);
    if (tri_.ghost(at) || !tri_.inside(at)) return;
    for (int k = 0; k < 3; ++k)
      if (p(tri_.vertex(at, k)) == c) return;
    tri_.find_cavity(at, c);
    bool blocked = false, splits = false;
    for (const auto& [u, w] : tri_.cavity_boundary())
      if (tri_.kept(u, w) && encroaches(c, p(u), p(w))) {
        split_queue_.push_back({std::min(u, w), std::max(u, w), true});
        Vec2 m;
        splits = splits || split_point(u, w, m);
        blocked = true;
      }
    if (blocked) {
      if (splits) check(t);
      return;
    }
    const uint32_t i = tri_.add_point(c);
    on_segment_.push_back(kNone);
    new_points_.push_back(i);
    joined(i, tri_.fill_cavity(i));
  }

  // Checks the triangles around the new point i, and queues the segments facing it, which i
  // may encroach upon.
  void joined(uint32_t i, const std::vector<uint32_t>& around) {
    for (uint32_t t : around) {
      check(t);
      const int k = tri_.corner(t, i);
      const uint32_t u = tri_.vertex(t, (k + 1) % 3), w = tri_.vertex(t, (k + 2) % 3);
      if (u != kInfiniteVertex && w != kInfiniteVertex && tri_.kept(u, w))
        split_queue_.push_back({std::min(u, w), std::max(u, w), false});
    }
  }

  // Edges shorter than this fraction of the domain's diagonal are not refined further.
  static constexpr double kSizeFloor = 1e-12;
  // A point within this fraction of a hull edge's length of it lies on it.
  static constexpr double kOnSegment = 1e-9;

  Triangulation2d& tri_;
  double min_length_ = 0;
  const uint32_t inputs_;
  const double sin_min_;
  const size_t max_new_points_;
  double max_area_ = 0;
  std::vector<std::array<uint32_t, 2>> segments_;      // the input segments
  std::unordered_map<uint64_t, uint32_t> segment_of_;  // kept edge -> its input segment
  std::vector<uint32_t> on_segment_;  // per point: the input segment a new point lies on
  std::vector<Split> split_queue_;
  std::priority_queue<Candidate> bad_;
  std::vector<uint32_t> new_points_;
  bool capped_ = false;
};

// Where q falls in the triangulation before refinement, as weights of a triangle's corners.
SteinerPoint place(Triangulation2d& before, const Vec2& q) {
  const uint32_t t = before.locate(q);
  const std::vector<Vec2>& p = before.points();
  SteinerPoint s{q, {0, 0, 0}, Vec3::Zero()};
  if (before.ghost(t)) {
    // Outside the hull by rounding: on the hull edge, by the projection. (Points on segments,
    // the hull's among them, are placed along their segment instead.)
    int i = 0;
    while (before.vertex(t, i) != kInfiniteVertex) ++i;
    const uint32_t a = before.vertex(t, (i + 1) % 3), b = before.vertex(t, (i + 2) % 3);
    const double f =
        std::clamp((q - p[a]).dot(p[b] - p[a]) / (p[b] - p[a]).squaredNorm(), 0.0, 1.0);
    s.corners = {a, b, a};
    s.weights = Vec3(1 - f, f, 0);
    return s;
  }
  const uint32_t a = before.vertex(t, 0), b = before.vertex(t, 1), c = before.vertex(t, 2);
  const double total = cross(p[b] - p[a], p[c] - p[a]);
  Vec3 w(cross(p[b] - q, p[c] - q), cross(p[c] - q, p[a] - q), cross(p[a] - q, p[b] - q));
  w = w.cwiseMax(0.0) / total;
  s.corners = {a, b, c};
  s.weights = w / w.sum();
  return s;
}

// Ruppert's method needs segments that meet only at their ends. Two segments at a point that
// run along one line to the same side overlap (a zero-area spike or a boundary folding back),
// and no refinement separates them: refused with the point named. Projected into a best-fit
// plane, such segments are collinear only to rounding, so an angle below 1e-9 radians counts.
void check_segments_do_not_fold(const std::vector<Vec2>& points,
                                const std::vector<std::pair<uint32_t, uint32_t>>& segments) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> ends;
  for (const auto& [a, b] : segments) {
    ends[a].push_back(b);
    ends[b].push_back(a);
  }
  for (const auto& [v, others] : ends)
    for (size_t i = 0; i < others.size(); ++i)
      for (size_t j = i + 1; j < others.size(); ++j) {
        const Vec2 &p = points[v], &u = points[others[i]], &w = points[others[j]];
        const Vec2 a = u - p, b = w - p;
        const bool folds = a.dot(b) > 0 && std::abs(cross(a, b)) <= 1e-9 * a.norm() * b.norm();
        if (others[i] != others[j] && folds)
          throw InputError("two boundary segments at vertex " + std::to_string(v) +
                           " overlap (a zero-area face or a boundary folding back): remove "
                           "degenerate faces first (mesh.clean)");
      }
}

}  // namespace

Refined2d delaunay_refine_2d(const std::vector<Vec2>& points, const Delaunay2dParams& params,
                             const Refine2dParams& refine, Progress& progress) {
  if (!(refine.min_angle >= 0 && refine.min_angle < 60))
    throw InputError("the smallest angle must be between 0 and 60 degrees");
  check_segments_do_not_fold(points, params.constraints);
  Refined2d out;
  Triangulation2d tri =
      constrained_delaunay(points, params, progress, out.triangulation.duplicates);
  Triangulation2d before = tri;
  Refiner refiner(tri, refine, !params.inside_only);
  refiner.run(progress);
  out.capped = refiner.capped();
  for (uint32_t i : refiner.new_points()) {
    const Vec2& q = tri.points()[i];
    const uint32_t s = refiner.on_segment(i);
    if (s == kNone) {
      out.new_points.push_back(place(before, q));
      continue;
    }
    // On an input segment: along it (its neighbours may be slivers of collinear points).
    const auto [a, b] = refiner.segment(s);
    const Vec2 &pa = points[a], &pb = points[b];
    const double f = std::clamp((q - pa).dot(pb - pa) / (pb - pa).squaredNorm(), 0.0, 1.0);
    out.new_points.push_back({q, {a, b, a}, Vec3(1 - f, f, 0)});
  }
  out.triangulation.triangles = tri.inside_triangles();
  const std::vector<Vec2>& p = tri.points();
  for (const auto& t : out.triangulation.triangles) {
    double length[3];
    for (int k = 0; k < 3; ++k) length[k] = (p[t[(k + 2) % 3]] - p[t[(k + 1) % 3]]).norm();
    const double quality = *std::min_element(length, length + 3) *
                           cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]) /
                           (length[0] * length[1] * length[2]);
    out.small_input_angle_triangles += quality < refiner.sin_min();
  }
  return out;
}

}  // namespace polylab
