#include "core/simplification/qem_simplification.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/simplification/distance_tracking.h"

namespace polylab {

namespace {

// A symmetric 4x4 quadric x^T A x + 2 b^T x + c: the sum of squared distances to planes.
struct Quadric {
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;

  static Quadric plane(const Vec3& n, double d, double weight) {
    Quadric q;
    q.a00 = weight * n.x() * n.x();
    q.a01 = weight * n.x() * n.y();
    q.a02 = weight * n.x() * n.z();
    q.a11 = weight * n.y() * n.y();
    q.a12 = weight * n.y() * n.z();
    q.a22 = weight * n.z() * n.z();
    q.b0 = weight * n.x() * d;
    q.b1 = weight * n.y() * d;
    q.b2 = weight * n.z() * d;
    q.c = weight * d * d;
    return q;
  }
  Quadric& operator+=(const Quadric& o) {
    a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
    b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c;
    return *this;
  }
  Quadric operator+(const Quadric& o) const {
    Quadric q = *this;
    q += o;
    return q;
  }
  double eval(const Vec3& x) const {
    const double ax = a00 * x.x() + a01 * x.y() + a02 * x.z();
    const double ay = a01 * x.x() + a11 * x.y() + a12 * x.z();
    const double az = a02 * x.x() + a12 * x.y() + a22 * x.z();
    return std::max(
        0.0, x.x() * ax + x.y() * ay + x.z() * az + 2 * (b0 * x.x() + b1 * x.y() + b2 * x.z()) + c);
  }
  // The minimizer, regularized toward `near`: (A + e I) x = -b + e near with e = 1e-3 of A's
  // trace. Where the quadric is well conditioned this is its optimum (to 1e-3); in directions
  // where it is flat (nearly coplanar planes, valleys) the vertex stays at `near` instead of
  // running off, like the truncated pseudo-inverse of Lindstrom (2000), at the cost of one
  // 3x3 Cholesky solve. A is positive semidefinite, so A + e I is definite.
  Vec3 minimizer(const Vec3& near) const {
    const double e = 1e-3 * (a00 + a11 + a22) + 1e-300;
    const double m00 = a00 + e, m11 = a11 + e, m22 = a22 + e;
    const double r0 = -b0 + e * near.x(), r1 = -b1 + e * near.y(), r2 = -b2 + e * near.z();
    const double l10 = a01 / m00, l20 = a02 / m00;
    const double d1 = m11 - l10 * a01;
    const double l21 = (a12 - l20 * a01) / d1;
    const double d2 = m22 - l20 * a02 - l21 * l21 * d1;
    const double y0 = r0, y1 = r1 - l10 * y0, y2 = r2 - l20 * y0 - l21 * y1;
    const double x2 = y2 / d2, x1 = y1 / d1 - l21 * x2, x0 = y0 / m00 - l10 * x1 - l20 * x2;
    const Vec3 x(x0, x1, x2);
    return x.allFinite() ? x : near;
  }
};

// A min-heap of edges with their positions tracked, so a key changes in place in O(log n) and
// the heap never holds stale entries (a lazy queue grows several times larger and spends its
// time on cache misses). Each entry is one 64-bit word: the key's float bits (non-negative
// floats order like their bits) above the edge index. The key keeps 3 mantissa bits, so keys
// within 12.5% of each other tie and come out in edge order: consecutive collapses then touch
// neighbouring memory (the mesh's own order is spatially coherent), which saves about a tenth
// of the time and changed no measured error by more than 1%.
class EdgeHeap {
 public:
  explicit EdgeHeap(size_t edges) : position_(edges, kAbsent) {}
  static constexpr int kMantissaBits = 3;  // of the keys' floats that order the heap
  /// Keys within this factor of the top key's lower end (top_key) tie with it.
  static constexpr double kTieRatio = 1.0 + 1.0 / (1 << kMantissaBits);
  bool empty() const { return heap_.empty(); }
  uint32_t top() const { return uint32_t(heap_.front()); }
  float top_key() const {
    const uint32_t bits = uint32_t(heap_.front() >> 32);
    float key;
    std::memcpy(&key, &bits, sizeof key);
    return key;
  }
  bool contains(uint32_t e) const { return position_[e] != kAbsent; }
  /// Whether edge e with this key would come out before everything in the heap.
  bool precedes_all(uint32_t e, float key) const {
    return heap_.empty() || order(key, e) < heap_.front();
  }

  /// Fills the heap with every edge that has a key (NaN: none) at once: O(n) heapify.
  void build(const std::vector<float>& keys) {
    heap_.clear();
    for (uint32_t e = 0; e < keys.size(); ++e)
      if (keys[e] == keys[e]) {
        position_[e] = uint32_t(heap_.size());
        heap_.push_back(order(keys[e], e));
      }
    for (size_t i = heap_.size() / kArity + 1; i-- > 0;) down(uint32_t(i));
  }
  void set(uint32_t e, float key) {
    const uint64_t x = order(key, e);
    if (position_[e] == kAbsent) {
      position_[e] = uint32_t(heap_.size());
      heap_.push_back(x);
      up(position_[e]);
    } else {
      const uint32_t i = position_[e];
      const uint64_t old = heap_[i];
      heap_[i] = x;
      if (x < old)
        up(i);
      else
        down(i);
    }
  }
  void remove(uint32_t e) {
    const uint32_t i = position_[e];
    if (i == kAbsent) return;
    position_[e] = kAbsent;
    const uint64_t last = heap_.back();
    heap_.pop_back();
    if (i == heap_.size()) return;
    heap_[i] = last;
    position_[uint32_t(last)] = i;
    up(i);
    down(position_[uint32_t(last)]);
  }

 private:
  static uint64_t order(float key, uint32_t e) {
    uint32_t bits;
    std::memcpy(&bits, &key, sizeof bits);
    bits &= kKeyMask;
    return (uint64_t(bits) << 32) | e;
  }
  static constexpr uint32_t kAbsent = UINT32_MAX;
  // Sign, exponent and kMantissaBits mantissa bits (0xFFF00000).
  static constexpr uint32_t kKeyMask = ~((1u << (23 - kMantissaBits)) - 1);
  // Four children per node: half the depth of a binary heap, and siblings share a cache line.
  static constexpr uint32_t kArity = 4;
  void place(uint32_t i, uint64_t x) {
    heap_[i] = x;
    position_[uint32_t(x)] = i;
  }
  void up(uint32_t i) {
    const uint64_t x = heap_[i];
    while (i > 0) {
      const uint32_t parent = (i - 1) / kArity;
      if (!(x < heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, x);
  }
  void down(uint32_t i) {
    const uint64_t x = heap_[i];
    const uint32_t n = uint32_t(heap_.size());
    for (;;) {
      const uint32_t first = kArity * i + 1;
      if (first >= n) break;
      uint32_t child = first;
      const uint32_t last = std::min(first + kArity, n);
      for (uint32_t c = first + 1; c < last; ++c)
        if (heap_[c] < heap_[child]) child = c;
      if (!(heap_[child] < x)) break;
      place(i, heap_[child]);
      i = child;
    }
    place(i, x);
  }
  std::vector<uint64_t> heap_;
  std::vector<uint32_t> position_;
};

class Simplifier {
 public:
  Simplifier(HalfedgeMesh& mesh, const QemParams& params)
      : m_(mesh), p_(params), heap_(mesh.edges_size()) {
    quadric_.resize(m_.vertices_size());
    normal_ = m_.get_vertex_property<Vec3>("v:normal");
    color_ = m_.get_vertex_property<Eigen::Vector3f>("v:color");
    vtex_ = m_.get_vertex_property<Vec2>("v:texcoord");
    htex_ = m_.get_halfedge_property<Vec2>("h:texcoord");
    initialize_quadrics();
    const bool track =
        p_.track_distance == DistanceTracking::On ||
        (p_.track_distance == DistanceTracking::Auto && m_.n_faces() <= kAutoTrackingFaces);
    if (track) {
      tracker_ = std::make_unique<DistanceTracker>(m_);
      tracked_key_.assign(m_.edges_size(), 0.f);
    }
  }

  QemReport run(Progress& progress) {
    QemReport report;
    report.faces_before = m_.n_faces();
    report.tracked = tracker_ != nullptr;
    size_t faces = report.faces_before;
    const size_t target = std::min(p_.target_faces, faces);
    {
      std::vector<float> keys(m_.edges_size(), NAN);
      for (EdgeId e : m_.edges()) keys[e.idx()] = key(e);
      heap_.build(keys);
    }
    const double to_remove = double(faces - target);
    const double max_squared_error = p_.max_error * p_.max_error;
    while (!heap_.empty() && faces > target) {
      if ((report.collapses & 0x3FF) == 0 && to_remove > 0)
        progress.step(double(report.faces_before - faces) / to_remove, "collapsing edges");
      const EdgeId e(heap_.top());
      const float cost = heap_.top_key();
      heap_.remove(e.idx());
      // With tracking, the key also holds the weighted distance: it no longer bounds the
      // quadric error, so the bound is checked collapse by collapse below.
      if (!tracker_ && cost > max_squared_error) {
        report.stopped_by_error = true;
        break;
      }
      const HalfedgeId first = m_.halfedge(e, 0);
      HalfedgeId h = first;
      const VertexId a = m_.from_vertex(h), b = m_.to_vertex(h);
      const Quadric q = quadric_[a.idx()] + quadric_[b.idx()];
      // The best position first; where it would fold or squeeze a face, the endpoints and the
      // midpoint (Garland and Heckbert's fallback). A fallback that costs more than the next
      // edge in the queue goes back into it with its real cost (and when it comes out again,
      // the best position fails again and the fallback is taken).
      double best_error;
      const Vec3 options[4] = {best_position(q, m_.position(a), m_.position(b), best_error),
                               m_.position(b), m_.position(a),
                               0.5 * (m_.position(a) + m_.position(b))};
      int chosen = -1;
      double chosen_error = INFINITY;
      bool refused_by_error = false;
      // The tracker measures distances to the surface, not along boundaries and features:
      // there the quadric's bound (of its heavily weighted constraint planes) still holds.
      const double option_bound =
          tracker_ && !locked(a) && !locked(b) ? INFINITY : max_squared_error;
      for (int i = 0; i < 4; ++i) {
        const double error = i == 0 ? best_error : q.eval(options[i]);
        if (error >= chosen_error) continue;
        if (error > option_bound) {
          refused_by_error = true;
          continue;
        }
        // Prefer removing the vertex that is not on the boundary or a feature.
        HalfedgeId g = locked(a) && !locked(b) ? m_.opposite(first) : first;
        if (can_collapse(g, options[i]) || can_collapse(g = m_.opposite(g), options[i])) {
          chosen = i;
          chosen_error = error;
          h = g;
        }
        if (i == 0 && chosen == 0) break;
      }
      // Refused now, an edge gets another chance when a collapse nearby changes it.
      if (chosen < 0) {
        report.stopped_by_error |= tracker_ && refused_by_error;
        has_refused_edge_[a.idx()] = has_refused_edge_[b.idx()] = 1;
        continue;
      }
      double error_bound = std::sqrt(chosen_error);
      if (tracker_) {
        // The real key adds the tracked distance. The heap holds the quadric part plus the
        // distance last measured for the edge, which a collapse nearby may have made smaller
        // than the truth: if the measured key falls behind the next edge, it goes back in.
        const double next = heap_.empty() ? INFINITY : EdgeHeap::kTieRatio * heap_.top_key();
        const double limit =
            std::sqrt(std::max(0.0, next - chosen_error) / kDistanceWeight);  // not first beyond
        tracker_->prepare(m_, h, options[chosen]);
        auto measure = [this](double bound) {
          const double d = tracker_->from_original(bound);
          return d > bound ? d : tracker_->to_original(d, bound);
        };
        double distance = measure(limit);
        auto real_key = [&] { return float(chosen_error + kDistanceWeight * distance * distance); };
        // A lower bound that still comes first (keys tie in bins) needs the whole measure.
        if (distance > limit && heap_.precedes_all(e.idx(), real_key()))
          distance = measure(INFINITY);
        tracked_key_[e.idx()] = float(kDistanceWeight * distance * distance);
        if (!heap_.precedes_all(e.idx(), real_key())) {
          heap_.set(e.idx(), real_key());
          continue;
        }
        if (distance > p_.max_error) {
          report.stopped_by_error = true;  // when the target is not reached in the end
          has_refused_edge_[a.idx()] = has_refused_edge_[b.idx()] = 1;
          continue;
        }
        error_bound = distance;
      } else if (chosen > 0 && !heap_.precedes_all(e.idx(), float(chosen_error))) {
        heap_.set(e.idx(), float(chosen_error));
        continue;
      }
      const size_t removed = (m_.is_boundary(h) || m_.is_boundary(m_.opposite(h))) ? 1 : 2;
      if (p_.on_collapse)
        p_.on_collapse({uint32_t(h.idx()), options[chosen], chosen_error, error_bound},
                       faces - removed);
      collapse_to(h, options[chosen], q);
      if (tracker_) tracker_->commit();
      faces -= removed;
      ++report.collapses;
      report.max_error = std::max(report.max_error, error_bound);
    }
    report.faces_after = faces;
    if (tracker_ && faces <= target) report.stopped_by_error = false;
    return report;
  }

 private:
  bool locked(VertexId v) const { return constrained_[v.idx()] != 0; }

  void initialize_quadrics() {
    constrained_.assign(m_.vertices_size(), 0);
    has_refused_edge_.assign(m_.vertices_size(), 0);
    for (FaceId f : m_.faces()) {
      if (m_.valence(f) != 3)
        throw InputError("quadric simplification needs triangles; run mesh.triangulate first");
      const HalfedgeId h = m_.halfedge(f);
      const Vec3 &p0 = m_.position(m_.from_vertex(h)), &p1 = m_.position(m_.to_vertex(h)),
                 &p2 = m_.position(m_.to_vertex(m_.next(h)));
      const Vec3 cross = (p1 - p0).cross(p2 - p0);
      const double area = 0.5 * cross.norm();
      if (!(area > 0)) continue;
      const Vec3 n = cross.normalized();
      // Unweighted planes, as Garland and Heckbert: area weights let small protruding features
      // (ear tips, noses) collapse early, which raised the Hausdorff error in our tests.
      Quadric q = Quadric::plane(n, -n.dot(p0), 1.0);
      for (VertexId v : m_.vertices(f)) quadric_[v.idx()] += q;
    }
    const double cos_feature = std::cos(p_.feature_angle * M_PI / 180);
    for (EdgeId e : m_.edges()) {
      const bool boundary = m_.is_boundary(e);
      bool feature = false;
      if (!boundary && p_.feature_angle > 0)
        feature = face_normal(m_, m_.face(e, 0)).dot(face_normal(m_, m_.face(e, 1))) < cos_feature;
      if (!(boundary ? p_.preserve_boundary : feature)) continue;
      // A plane through the edge, perpendicular to each adjacent face, heavily weighted.
      for (int side = 0; side < 2; ++side) {
        const HalfedgeId h = m_.halfedge(e, side);
        if (m_.is_boundary(h)) continue;
        const Vec3 &p0 = m_.position(m_.from_vertex(h)), &p1 = m_.position(m_.to_vertex(h));
        const Vec3 fn = face_normal(m_, m_.face(h));
        Vec3 n = (p1 - p0).cross(fn);
        if (!(n.norm() > 0)) continue;
        n.normalize();
        const double weight = 100;
        const Quadric q = Quadric::plane(n, -n.dot(p0), weight);
        quadric_[m_.from_vertex(h).idx()] += q;
        quadric_[m_.to_vertex(h).idx()] += q;
      }
      constrained_[m_.vertex(e, 0).idx()] = constrained_[m_.vertex(e, 1).idx()] = 1;
    }
  }

  // Where the merged quadric q of an edge (pa, pb) puts the new vertex, and its error. The
  // regularized minimizer is pulled slightly toward the midpoint; where an endpoint is
  // exactly right (a corner held by constraint planes) or better, that endpoint wins.
  // Recomputed when the edge comes out of the queue rather than stored: a few dozen flops
  // are cheaper than a cache miss into a per-edge array.
  static Vec3 best_position(const Quadric& q, const Vec3& pa, const Vec3& pb, double& error) {
    const Vec3 mid = 0.5 * (pa + pb);
    Vec3 best = q.minimizer(mid);
    error = q.eval(best);
    for (const Vec3& x : {pa, pb, mid}) {
      const double e = q.eval(x);
      if (e < error) best = x, error = e;
    }
    return best;
  }
  // The heap key of edge e: its error (single precision is plenty to order collapses).
  float key(EdgeId e) const {
    const HalfedgeId h = m_.halfedge(e, 0);
    const VertexId a = m_.from_vertex(h), b = m_.to_vertex(h);
    double error;
    best_position(quadric_[a.idx()] + quadric_[b.idx()], m_.position(a), m_.position(b), error);
    return float(error);
  }
  void update(EdgeId e) { heap_.set(e.idx(), tracker_ ? key(e) + tracked_key_[e.idx()] : key(e)); }

  // Topology (link condition), no flipped or degenerate faces, the aspect-ratio cap, and
  // texture seams that stay consistent.
  bool can_collapse(HalfedgeId h, const Vec3& x) {
    if (!is_collapse_ok(m_, h)) return false;
    const VertexId v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    const FaceId fl = m_.face(h), fr = m_.face(m_.opposite(h));
    for (VertexId v : {v0, v1}) {
      for (HalfedgeId g : m_.halfedges(v)) {
        const FaceId f = m_.face(g);
        if (!f.is_valid() || f == fl || f == fr) continue;
        // The face's corners other than v, with v0 or v1 at x.
        const Vec3 &p1 = m_.position(m_.to_vertex(g)), &p2 = m_.position(m_.to_vertex(m_.next(g)));
        const Vec3& p0 = m_.position(v);
        const Vec3 q1 = m_.to_vertex(g) == v0 || m_.to_vertex(g) == v1 ? x : p1;
        const Vec3 q2 = m_.to_vertex(m_.next(g)) == v0 || m_.to_vertex(m_.next(g)) == v1 ? x : p2;
        const Vec3 before = (p1 - p0).cross(p2 - p0), after = (q1 - x).cross(q2 - x);
        const double la = after.norm(), lb = before.norm();
        if (!(la > 1e-12 * (q1 - x).squaredNorm())) return false;  // degenerate
        if (lb > 0 && before.dot(after) < 0.5 * la * lb)
          return false;  // flips or turns > 60 degrees
        if (p_.max_aspect_ratio > 0 && triangle_aspect_ratio(x, q1, q2) > p_.max_aspect_ratio)
          return false;
      }
    }
    if (htex_ && !seams_allow(h)) return false;
    return true;
  }

  // Corner texture coordinates: the UVs of v0 (and v1) around their fans must be those seen in
  // the faces on the collapsed edge, and a seam must run along the edge at both ends or at
  // neither; otherwise the collapse would tear or stretch the seam.
  bool seams_allow(HalfedgeId h) const {
    const HalfedgeId o = m_.opposite(h);
    const VertexId v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    const bool left = !m_.is_boundary(h), right = !m_.is_boundary(o);
    const Vec2 u0l = left ? htex_[m_.prev(h)] : Vec2(NAN, NAN),
               u1l = left ? htex_[h] : Vec2(NAN, NAN);
    const Vec2 u0r = right ? htex_[o] : Vec2(NAN, NAN),
               u1r = right ? htex_[m_.prev(o)] : Vec2(NAN, NAN);
    if (left && right && ((u0l == u0r) != (u1l == u1r))) return false;
    for (VertexId v : {v0, v1}) {
      const Vec2 &l = v == v0 ? u0l : u1l, &r = v == v0 ? u0r : u1r;
      for (HalfedgeId g : m_.halfedges(v)) {
        const HalfedgeId in = m_.opposite(g);  // points to v
        if (m_.is_boundary(in)) continue;
        if (!(htex_[in] == l) && !(htex_[in] == r)) return false;
      }
    }
    return true;
  }

  void collapse_to(HalfedgeId h, const Vec3& x, const Quadric& q) {
    const VertexId v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    const Vec3 p0 = m_.position(v0), p1 = m_.position(v1);
    const Vec3 d = p1 - p0;
    const double t =
        d.squaredNorm() > 0 ? std::clamp((x - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.5;
    if (normal_) {
      const Vec3 n = (1 - t) * normal_[v0] + t * normal_[v1];
      normal_[v1] = n.norm() > 0 ? Vec3(n.normalized()) : normal_[v1];
    }
    if (color_) color_[v1] = float(1 - t) * color_[v0] + float(t) * color_[v1];
    if (vtex_) vtex_[v1] = (1 - t) * vtex_[v0] + t * vtex_[v1];
    // Corner UVs: remember every surviving face's corners, then write them back after the
    // collapse (which may move corners between halfedges), with the merged wedges blended.
    corners_.clear();
    if (htex_) {
      const HalfedgeId o = m_.opposite(h);
      const bool left = !m_.is_boundary(h), right = !m_.is_boundary(o);
      const Vec2 u0l = left ? htex_[m_.prev(h)] : Vec2(NAN, NAN),
                 u1l = left ? htex_[h] : Vec2(NAN, NAN);
      const Vec2 u0r = right ? htex_[o] : Vec2(NAN, NAN),
                 u1r = right ? htex_[m_.prev(o)] : Vec2(NAN, NAN);
      const Vec2 nl = (1 - t) * u0l + t * u1l, nr = (1 - t) * u0r + t * u1r;
      const FaceId fl = m_.face(h), fr = m_.face(o);
      for (VertexId v : {v0, v1})
        for (HalfedgeId g : m_.halfedges(v)) {
          const FaceId f = m_.face(g);
          if (!f.is_valid() || f == fl || f == fr) continue;
          for (HalfedgeId k : m_.halfedges(f)) {
            const VertexId w = m_.to_vertex(k);
            Vec2 uv = htex_[k];
            if (w == v0 || w == v1) uv = (uv == (w == v0 ? u0l : u1l)) ? nl : nr;
            corners_.push_back({f, w == v0 ? v1 : w, uv});
          }
        }
    }
    // The edges that disappear: h's, and one edge of each triangle on it.
    const EdgeId gone[3] = {
        m_.edge(h), m_.is_boundary(h) ? m_.edge(h) : m_.edge(m_.prev(h)),
        m_.is_boundary(m_.opposite(h)) ? m_.edge(h) : m_.edge(m_.next(m_.opposite(h)))};
    collapse(m_, h);
    for (EdgeId e : gone) heap_.remove(e.idx());
    m_.position(v1) = x;
    quadric_[v1.idx()] = q;
    constrained_[v1.idx()] |= constrained_[v0.idx()];
    for (const Corner& c : corners_)
      for (HalfedgeId k : m_.halfedges(c.face))
        if (m_.to_vertex(k) == c.vertex) htex_[k] = c.uv;
    for (HalfedgeId g : m_.halfedges(v1)) update(m_.edge(g));
    // Edges refused earlier (a fold, a squeezed face) may be fine now that v1 moved: those
    // at v1's neighbours get another chance.
    for (HalfedgeId g : m_.halfedges(v1)) {
      const VertexId w = m_.to_vertex(g);
      if (!has_refused_edge_[w.idx()]) continue;
      has_refused_edge_[w.idx()] = 0;
      for (HalfedgeId k : m_.halfedges(w))
        if (!heap_.contains(m_.edge(k).idx())) update(m_.edge(k));
    }
  }

  struct Corner {
    FaceId face;
    VertexId vertex;
    Vec2 uv;
  };

  HalfedgeMesh& m_;
  const QemParams& p_;
  std::vector<Quadric> quadric_;
  std::vector<uint8_t> constrained_;
  std::vector<uint8_t> has_refused_edge_;  // per vertex: an edge at it was refused, left the heap
  EdgeHeap heap_;
  VertexProperty<Vec3> normal_;
  VertexProperty<Eigen::Vector3f> color_;
  VertexProperty<Vec2> vtex_;
  HalfedgeProperty<Vec2> htex_;
  std::vector<Corner> corners_;
  // With tracking: the distance tracker, and per edge the weighted squared distance last
  // measured for it (the part of its key beyond the quadric).
  std::unique_ptr<DistanceTracker> tracker_;
  std::vector<float> tracked_key_;
  // The weight of the squared tracked distance against the quadric error, which sums squared
  // distances over all the planes merged into a vertex: large enough that the distance
  // decides the order, while the quadric still orders collapses where it is zero (flat
  // regions). 100 gave the bunny's lowest Hausdorff error of the weights from 1 to 10^6.
  static constexpr double kDistanceWeight = 100;
};

}  // namespace

void replay_collapses(HalfedgeMesh& mesh, const std::vector<QemCollapse>& log, size_t begin,
                      size_t end) {
  for (size_t i = begin; i < end && i < log.size(); ++i) {
    const HalfedgeId h(log[i].halfedge);
    const VertexId kept = mesh.to_vertex(h);
    collapse(mesh, h);
    mesh.position(kept) = log[i].position;
  }
}

QemReport simplify_qem(HalfedgeMesh& mesh, const QemParams& params, Progress& progress) {
  if (!(params.max_error >= 0)) throw InputError("the maximum error must not be negative");
  if (params.feature_angle < 0 || params.feature_angle > 180)
    throw InputError("the feature angle must be in [0, 180]");
  if (params.max_aspect_ratio != 0 && params.max_aspect_ratio < 1)
    throw InputError("the aspect ratio cap must be at least 1");
  mesh.garbage_collection();
  if (mesh.n_faces() == 0) throw InputError("simplification needs a mesh with faces");
  Simplifier s(mesh, params);
  return s.run(progress);
}

}  // namespace polylab
