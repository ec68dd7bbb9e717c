#include "core/simplification/qem_simplification.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "core/mesh/operators.h"
#include "core/simplification/distance_tracking.h"
#include "core/simplification/quadric.h"

namespace polylab {

namespace {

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
  Simplifier(HalfedgeMesh& mesh, const QemParams& params, qem::InitialQuadrics& q, bool track)
      : m_(mesh),
        p_(params),
        quadric_(q.quadric),
        constrained_(q.constrained),
        heap_(mesh.edges_size()),
        blend_(mesh) {
    has_refused_edge_.assign(m_.vertices_size(), 0);
    htex_ = m_.get_halfedge_property<Vec2>("h:texcoord");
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
      const qem::Quadric q = quadric_[a.idx()] + quadric_[b.idx()];
      // The best position first; where it would fold or squeeze a face, the endpoints and the
      // midpoint (Garland and Heckbert's fallback). A fallback that costs more than the next
      // edge in the queue goes back into it with its real cost (and when it comes out again,
      // the best position fails again and the fallback is taken).
      double best_error;
      const Vec3 options[4] = {qem::best_position(q, m_.position(a), m_.position(b), best_error),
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
        p_.on_collapse({m_.from_vertex(h).idx(), m_.to_vertex(h).idx(), options[chosen],
                        chosen_error, error_bound},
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

  // The heap key of edge e: its error (single precision is plenty to order collapses).
  float key(EdgeId e) const {
    const HalfedgeId h = m_.halfedge(e, 0);
    const VertexId a = m_.from_vertex(h), b = m_.to_vertex(h);
    double error;
    qem::best_position(quadric_[a.idx()] + quadric_[b.idx()], m_.position(a), m_.position(b),
                       error);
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
        // The face's other corners are neither v0 nor v1 (only fl and fr hold both).
        if (!qem::moved_face_ok(m_.position(v), m_.position(m_.to_vertex(g)),
                                m_.position(m_.to_vertex(m_.next(g))), x, p_.max_aspect_ratio))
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

  void collapse_to(HalfedgeId h, const Vec3& x, const qem::Quadric& q) {
    const VertexId v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    const double t = blend_.merge(v0, v1, x);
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
  std::vector<qem::Quadric>& quadric_;
  std::vector<uint8_t>& constrained_;
  std::vector<uint8_t> has_refused_edge_;  // per vertex: an edge at it was refused, left the heap
  EdgeHeap heap_;
  qem::VertexBlend blend_;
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
    collapse(mesh, mesh.find_halfedge(VertexId(log[i].from), VertexId(log[i].to)));
    mesh.position(VertexId(log[i].to)) = log[i].position;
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
  std::vector<uint32_t> corners = qem::triangle_corners(mesh);
  qem::InitialQuadrics quadrics = qem::initial_quadrics(mesh, corners, params);
  const bool track =
      params.track_distance == DistanceTracking::On ||
      (params.track_distance == DistanceTracking::Auto && mesh.n_faces() <= kAutoTrackingFaces);
  // The distance tracker and the corner UVs' seams need the halfedge mesh; the rest runs on
  // compact arrays in batches.
  if (!track && !mesh.has_halfedge_property("h:texcoord"))
    return qem::batched_collapses(mesh, params, std::move(corners), quadrics, progress);
  Simplifier s(mesh, params, quadrics, track);
  return s.run(progress);
}

}  // namespace polylab
