// Quadric simplification in passes over compact arrays, after meshoptimizer's simplifier
// (Kapoulkine) and Garland and Heckbert's independent-set variant: each pass ranks every edge
// by its quadric error once, then collapses them in that order up to an error limit, each
// vertex at most once per pass. The triangles are an index buffer; each vertex lists the two
// other corners of each of its triangles (its fan), rebuilt each pass, and a collapse only
// maps its vertex to the one it merges into. So the loop reads a vertex's neighbours in one
// contiguous run instead of walking a halfedge mesh. A collapse touches only its two
// vertices, so the other edges' ranks stay exact within a pass; their links and the faces
// they move are tested when they come up, against the mesh as it is then. The halfedge mesh
// is built again from the arrays at the end.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/mesh/build.h"
#include "core/parallel/parallel_for.h"
#include "core/simplification/quadric.h"

namespace polylab::qem {

namespace {

struct Candidate {
  uint32_t a, b;
  float error;
};

// Non-negative floats order like their bits; the sign, exponent and one mantissa bit make
// 512 buckets, so edges within a factor of 1.5 of each other tie and stay in edge order:
// a pass then sweeps the mesh once per bucket, touching neighbouring memory. Three bits, as
// the halfedge loop's heap keeps, gave errors a few per cent lower for a slower loop.
uint32_t bucket(float error) {
  uint32_t bits;
  std::memcpy(&bits, &error, sizeof bits);
  return bits >> 22;
}
constexpr uint32_t kBuckets = 1u << 10;

// A triangle at vertex v: its next two corners, in order.
struct FanEntry {
  uint32_t u, w;
};

class BatchedSimplifier {
 public:
  BatchedSimplifier(HalfedgeMesh& mesh, const QemParams& params, std::vector<uint32_t> corners,
                    InitialQuadrics& q)
      : m_(mesh),
        p_(params),
        pos_(mesh.positions()),
        quadric_(q.quadric),
        constrained_(q.constrained),
        blend_(mesh),
        corners_(std::move(corners)) {
    face_.reserve(m_.n_faces());
    for (FaceId f : m_.faces()) face_.push_back(f.idx());
    corner_error_.assign(corners_.size(), NAN);
    const size_t n = m_.vertices_size();
    boundary_.assign(n, 0);
    for (VertexId v : m_.vertices()) boundary_[v.idx()] = m_.is_boundary(v);
    touched_.assign(n, 0);
    mark_.assign(n, 0);
    merged_into_.resize(n);
    for (uint32_t v = 0; v < n; ++v) merged_into_[v] = v;
  }

  QemReport run(Progress& progress) {
    QemReport report;
    report.faces_before = m_.n_faces();
    faces_ = report.faces_before;
    const size_t target = std::min(p_.target_faces, faces_);
    const double max_squared_error = p_.max_error * p_.max_error;
    auto step = [&] {
      progress.step(double(report.faces_before - faces_) /
                        double(std::max<size_t>(1, report.faces_before - target)),
                    "collapsing edges");
    };
    // On a cancel, the collapses made so far still reach the halfedge mesh: it stays valid.
    // (Its positions and attributes already change collapse by collapse.)
    try {
      while (faces_ > target) {
        step();
        rebuild_fans();
        bool over_bound = false;
        rank_edges(max_squared_error, over_bound);  // reads touched_: the last pass's
        for (const auto& [from, to] : pass_collapses_) touched_[from] = touched_[to] = 0;
        pass_collapses_.clear();
        // Most collapses remove two faces; edges ranked far beyond what this pass needs wait
        // for the next, when their neighbours' errors are known (meshoptimizer's pass limit).
        const size_t edge_goal = (faces_ - target) / 2;
        const float error_limit =
            edge_goal < ranked_.size() ? 1.5f * ranked_[edge_goal].error : INFINITY;
        bool done = false;
        serial_chunks(ranked_.size(), kSerialChunk, [&](size_t begin, size_t end) {
          for (size_t i = begin; i < end && !done; ++i) {
            read_ahead(i);
            const Candidate& c = ranked_[i];
            done = faces_ <= target || c.error > error_limit;
            if (done || touched_[c.a] || touched_[c.b]) continue;
            if (collapse_if_ok(c.a, c.b, max_squared_error, error_limit) &&
                (collapses_ & 0x3FF) == 0)
              step();
          }
        });
        if (pass_collapses_.empty()) {
          report.stopped_by_error = over_bound;
          break;
        }
      }
    } catch (...) {
      write_back();
      throw;
    }
    write_back();
    report.faces_after = faces_;
    report.collapses = collapses_;
    report.max_error = max_error_;
    return report;
  }

 private:
  // The index buffer with this pass's merges made: each corner renamed to the vertex it merged
  // into (a vertex merges at most once a pass, into one that does not, so one step is enough),
  // and the triangles that now use a vertex twice dropped, the others kept in order.
  void apply_merges() {
    size_t live = 0;
    for (size_t t = 0; t < corners_.size(); t += 3) {
      const uint32_t x = merged_into_[corners_[t]], y = merged_into_[corners_[t + 1]],
                     z = merged_into_[corners_[t + 2]];
      if (x == y || y == z || z == x) continue;
      corners_[live] = x, corners_[live + 1] = y, corners_[live + 2] = z;
      for (int k = 0; k < 3; ++k) corner_error_[live + k] = corner_error_[t + k];
      face_[live / 3] = face_[t / 3];
      live += 3;
    }
    corners_.resize(live);
    corner_error_.resize(live);
    face_.resize(live / 3);
  }

  // Each vertex's fan (a counting sort of the corners by vertex).
  void rebuild_fans() {
    apply_merges();
    const size_t n = m_.vertices_size();
    // Counted at v + 2 and summed, first_[v + 1] is where v's fan starts; filling it moves
    // it to where the fan ends, which is where v + 1's starts: first_ is then in place.
    first_.assign(n + 2, 0);
    serial_chunks(corners_.size(), kSerialChunk, [&](size_t begin, size_t end) {
      for (size_t c = begin; c < end; ++c) ++first_[corners_[c] + 2];
    });
    for (size_t v = 0; v < n; ++v) first_[v + 2] += first_[v + 1];
    fan_.resize(corners_.size());
    serial_chunks(corners_.size() / 3, kSerialChunk, [&](size_t begin, size_t end) {
      for (size_t t = 3 * begin; t < 3 * end; t += 3)
        for (int k = 0; k < 3; ++k)
          fan_[first_[corners_[t + k] + 1]++] = {corners_[t + (k + 1) % 3],
                                                 corners_[t + (k + 2) % 3]};
    });
    first_.pop_back();
  }

  // Calls f(u, w) for each live triangle (v, u, w) at a vertex v that has not merged this
  // pass, its corners as they are now; a triangle that a merge made degenerate is skipped.
  template <class F>
  void for_each_fan(uint32_t v, F&& f) const {
    for (uint32_t i = first_[v]; i < first_[v + 1]; ++i) {
      const uint32_t u = merged_into_[fan_[i].u], w = merged_into_[fan_[i].w];
      if (u != w && u != v && w != v) f(u, w);
    }
  }
  // How many live triangles at v (unmerged this pass) use the edge (v, w): 1 on a boundary.
  size_t edge_triangles(uint32_t v, uint32_t w) const {
    size_t n = 0;
    for_each_fan(v, [&](uint32_t a, uint32_t b) { n += a == w || b == w; });
    return n;
  }

  // Every edge once, with the error at its best position; those above the bound are left out.
  // Chunks of triangles run in parallel into their own lists, joined in chunk order.
  void rank_edges(double max_squared_error, bool& over_bound) {
    constexpr size_t kGrain = 1 << 14;
    const size_t triangles = corners_.size() / 3;
    const size_t chunks = (triangles + kGrain - 1) / kGrain;
    chunk_candidates_.resize(std::max(chunk_candidates_.size(), chunks));
    std::vector<uint8_t> chunk_over_bound(chunks, 0);
    parallel_for(triangles, kGrain, [&](size_t begin, size_t end) {
      std::vector<Candidate>& out = chunk_candidates_[begin / kGrain];
      out.clear();
      out.reserve(3 * (end - begin));  // at most three edges a triangle: no regrowth
      for (size_t t = 3 * begin; t < 3 * end; t += 3)
        for (int k = 0; k < 3; ++k) {
          const uint32_t a = corners_[t + k], b = corners_[t + (k + 1) % 3];
          // An inner edge is met twice, once each way; a boundary edge once.
          // An edge neither of whose vertices took part in a collapse last pass has the
          // quadrics and positions it had then: its rank is the one kept at its corner when
          // it was ranked there last pass.
          float& rank = corner_error_[t + k];
          if (a > b && !(boundary_[a] && boundary_[b] && edge_triangles(a, b) == 1)) {
            rank = NAN;
            continue;
          }
          if (std::isnan(rank) || touched_[a] || touched_[b]) {
            double error;
            best_position(quadric_[a] + quadric_[b], pos_[a], pos_[b], error);
            rank = error > max_squared_error ? kOverBound : float(error);
          }
          if (rank == kOverBound)
            chunk_over_bound[begin / kGrain] = 1;
          else
            out.push_back({a, b, rank});
        }
    });
    // A counting sort by bucket, stable: straight from the chunks' lists, in chunk order.
    std::vector<uint32_t> count(kBuckets + 1, 0);
    size_t total = 0;
    for (size_t c = 0; c < chunks; ++c) {
      for (const Candidate& e : chunk_candidates_[c]) ++count[bucket(e.error) + 1];
      total += chunk_candidates_[c].size();
      over_bound |= chunk_over_bound[c] != 0;
    }
    for (uint32_t i = 0; i < kBuckets; ++i) count[i + 1] += count[i];
    ranked_.resize(total);
    for (size_t c = 0; c < chunks; ++c)
      for (const Candidate& e : chunk_candidates_[c]) ranked_[count[bucket(e.error)]++] = e;
  }

  // The collapse loop is bound by cache misses that come in chains: a vertex's quadric and
  // fan start, then its fan, then the fan's vertices. Reading ahead what the next candidates'
  // collapses will read lets those misses overlap instead of each stalling a collapse in
  // turn: plain loads summed into a volatile (WebAssembly has no prefetch), each link of the
  // chain read nearer than the one it depends on, which has arrived by then. Candidates the
  // loop will skip (a vertex already touched this pass) are not read.
  void read_ahead(size_t i) {
    auto ahead = [&](size_t distance) -> const Candidate* {
      if (i + distance >= ranked_.size()) return nullptr;
      const Candidate& c = ranked_[i + distance];
      return touched_[c.a] | touched_[c.b] ? nullptr : &c;
    };
    double sum = 0;
    if (const Candidate* c = ahead(8))
      for (const uint32_t v : {c->a, c->b})
        sum += quadric_[v].a00 + quadric_[v].c + pos_[v].x() + double(first_[v]);
    if (const Candidate* c = ahead(4))
      for (const uint32_t v : {c->a, c->b}) sum += double(fan_[first_[v]].u);
    if (const Candidate* c = ahead(2))
      for (const uint32_t v : {c->a, c->b})
        for (uint32_t k = first_[v]; k < first_[v + 1]; ++k)
          sum += pos_[fan_[k].u].x() + double(merged_into_[fan_[k].u]);
    read_ahead_sum_ = sum;
  }

  // The link condition (Dey et al.; the topology stays): the two vertices' only common
  // neighbours are the apexes of the edge's triangles, an inner edge does not join two
  // boundary vertices, no triangle on the edge hangs by its other two (boundary) edges, and
  // the edge is not inside a tetrahedron. The same tests as is_collapse_ok, on the arrays,
  // except that a boundary loop of three edges is kept open instead of closed. The walk also
  // tells whether the faces that move stay good with the new vertex at x (moved_face_ok),
  // and counts the triangles on the edge.
  bool link_ok(uint32_t a, uint32_t b, const Vec3& x, bool& faces_good, size_t& apexes) {
    // b's fan: its neighbours stamped, the apexes found, the other triangles' moved faces
    // tested and their far edges kept for the tetrahedron test.
    ++stamp_;
    faces_good = true;
    uint32_t apex[2] = {UINT32_MAX, UINT32_MAX};
    apexes = 0;
    far_edges_.clear();
    for_each_fan(b, [&](uint32_t u, uint32_t w) {
      mark_[u] = mark_[w] = stamp_;
      if (u == a || w == a) {
        if (apexes < 2) apex[apexes] = u == a ? w : u;
        ++apexes;
        return;
      }
      far_edges_.push_back({u, w});
      faces_good = faces_good && moved_face_ok(pos_[b], pos_[u], pos_[w], x, p_.max_aspect_ratio);
    });
    if (apexes == 0 || apexes > 2) return false;
    if (apexes == 2 && (apex[0] == apex[1] || (boundary_[a] && boundary_[b]))) return false;
    // An edge can only be on the boundary if both its vertices are. Counted at a and b,
    // whose fans are current (an apex may have merged this pass).
    auto on_boundary = [&](uint32_t v, uint32_t w) {
      return boundary_[v] && boundary_[w] && edge_triangles(v, w) == 1;
    };
    for (size_t i = 0; i < apexes; ++i)
      if (on_boundary(a, apex[i]) && on_boundary(b, apex[i])) return false;
    // a's neighbours may only be stamped if they are apexes.
    auto joins_apexes = [&](uint32_t u, uint32_t w) {
      return apexes == 2 && ((u == apex[0] && w == apex[1]) || (u == apex[1] && w == apex[0]));
    };
    bool common = false, a_joins_apexes = false;
    for_each_fan(a, [&](uint32_t u, uint32_t w) {
      if (u == b || w == b) return;
      common |= (mark_[u] == stamp_ && u != apex[0] && u != apex[1]) ||
                (mark_[w] == stamp_ && w != apex[0] && w != apex[1]);
      a_joins_apexes |= joins_apexes(u, w);
      faces_good = faces_good && moved_face_ok(pos_[a], pos_[u], pos_[w], x, p_.max_aspect_ratio);
    });
    if (common) return false;
    // With two apexes, a triangle of each of a and b joining them is the tetrahedron.
    if (a_joins_apexes)
      for (const FanEntry& e : far_edges_)
        if (joins_apexes(e.u, e.w)) return false;
    return true;
  }

  // Whether every face that moves when a and b merge at x stays good.
  bool faces_ok(uint32_t a, uint32_t b, const Vec3& x) const {
    bool ok = true;
    for (const uint32_t v : {a, b})
      for_each_fan(v, [&](uint32_t u, uint32_t w) {
        const uint32_t other = v == a ? b : a;
        ok = ok && (u == other || w == other ||
                    moved_face_ok(pos_[v], pos_[u], pos_[w], x, p_.max_aspect_ratio));
      });
    return ok;
  }

  // The halfedge loop's choice of position: the best one, else the endpoints and the midpoint
  // (Garland and Heckbert's fallback), within the bound; one that costs more than this pass's
  // limit waits for a later pass.
  bool collapse_if_ok(uint32_t a, uint32_t b, double max_squared_error, float error_limit) {
    // Keep the vertex on a boundary or feature when only one of them is.
    const uint32_t from = constrained_[a] && !constrained_[b] ? b : a;
    const uint32_t to = from == a ? b : a;
    const Quadric q = quadric_[a] + quadric_[b];
    double best_error;
    const Vec3 options[4] = {best_position(q, pos_[a], pos_[b], best_error), pos_[b], pos_[a],
                             0.5 * (pos_[a] + pos_[b])};
    bool best_faces_ok;
    size_t removed;
    if (!link_ok(from, to, options[0], best_faces_ok, removed)) return false;
    int chosen = -1;
    double chosen_error = INFINITY;
    for (int i = 0; i < 4; ++i) {
      const double error = i == 0 ? best_error : q.eval(options[i]);
      if (error >= chosen_error || error > max_squared_error) continue;
      if (i == 0 ? best_faces_ok : faces_ok(from, to, options[i])) {
        chosen = i;
        chosen_error = error;
        if (i == 0) break;
      }
    }
    if (chosen < 0 || (chosen > 0 && chosen_error > error_limit)) return false;
    const Vec3 x = options[chosen];
    if (p_.on_collapse)
      p_.on_collapse({from, to, x, chosen_error, std::sqrt(chosen_error)}, faces_ - removed);
    blend_.merge(VertexId(from), VertexId(to), x);
    pos_[to] = x;
    quadric_[to] += quadric_[from];  // q: the same sums (addition commutes), without a copy
    constrained_[to] |= constrained_[from];
    boundary_[to] |= boundary_[from];
    merged_into_[from] = to;
    faces_ -= removed;
    touched_[from] = touched_[to] = 1;
    pass_collapses_.push_back({from, to});
    ++collapses_;
    max_error_ = std::max(max_error_, std::sqrt(chosen_error));
    return true;
  }

  // The mesh of the live triangles and vertices, in their order, with the attributes that
  // PolygonSoup carries (the positions and blended attributes are already in the mesh).
  // Building is linear and several times faster than making the collapses on the halfedges.
  void write_back() {
    apply_merges();
    PolygonSoup soup;
    std::vector<uint32_t> index(m_.vertices_size(), UINT32_MAX);
    std::vector<VertexId> kept;
    for (VertexId v : m_.vertices())
      if (merged_into_[v.idx()] == v.idx()) {
        index[v.idx()] = uint32_t(kept.size());
        kept.push_back(v);
        soup.positions.push_back(pos_[v.idx()]);
      }
    soup.face_vertices.reserve(corners_.size());
    soup.face_offsets.reserve(face_.size() + 1);
    for (size_t t = 0; t < corners_.size(); t += 3)
      soup.add_face({index[corners_[t]], index[corners_[t + 1]], index[corners_[t + 2]]});
    std::vector<FaceId> faces;
    faces.reserve(face_.size());
    for (uint32_t f : face_) faces.push_back(FaceId(f));
    add_soup_attributes(m_, kept, faces, soup);
    BuildResult built = build_mesh(soup);
    // The link condition keeps the mesh manifold; a repair here would be a bug above.
    if (!built.report.manifold() || built.report.degenerate_faces > 0)
      throw std::logic_error("batched collapses made a non-manifold mesh");
    m_ = std::move(built.mesh);
  }

  HalfedgeMesh& m_;
  const QemParams& p_;
  std::vector<Vec3>& pos_;
  std::vector<Quadric>& quadric_;
  std::vector<uint8_t>& constrained_;
  VertexBlend blend_;
  std::vector<uint32_t> corners_;  // the index buffer, as of the last apply_merges
  std::vector<uint32_t> face_;     // per triangle, the face of the input it was
  // Per corner, the rank of the edge to the next corner when it was last ranked there (NaN:
  // never; kOverBound: beyond the error bound).
  std::vector<float> corner_error_;
  static constexpr float kOverBound = -1;
  std::vector<uint32_t> first_;
  std::vector<FanEntry> fan_;  // vertex v's: fan_[first_[v] .. first_[v + 1])
  // Per vertex: the vertex it merged into (itself if none), whether it is on a boundary and
  // whether it merged or was merged into this pass (until the next pass has ranked its edges).
  std::vector<uint32_t> merged_into_;
  std::vector<uint8_t> boundary_, touched_;
  std::vector<std::vector<Candidate>> chunk_candidates_;  // rank_edges' per chunk
  std::vector<Candidate> ranked_;                         // the candidates in rank order
  std::vector<uint32_t> mark_;  // link_ok's stamps of a vertex's neighbours
  uint32_t stamp_ = 0;
  volatile double read_ahead_sum_ = 0;  // read_ahead's loads, kept from being optimized away
  std::vector<FanEntry> far_edges_;     // link_ok's
  // This pass's collapses (from, to), whose vertices' touched_ marks the next pass clears.
  std::vector<std::pair<uint32_t, uint32_t>> pass_collapses_;
  size_t collapses_ = 0;
  size_t faces_ = 0;
  double max_error_ = 0;
};

}  // namespace

QemReport batched_collapses(HalfedgeMesh& mesh, const QemParams& params,
                            std::vector<uint32_t> corners, InitialQuadrics& q, Progress& progress) {
  BatchedSimplifier s(mesh, params, std::move(corners), q);
  return s.run(progress);
}

}  // namespace polylab::qem
