#include "core/remeshing/isotropic_remeshing.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/geometry/random.h"
#include "core/measures/quality.h"
#include "core/memory_budget.h"
#include "core/mesh/locality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/parallel/parallel_for.h"
#include "core/remeshing/edge_flips.h"
#include "core/spatial/surface_walk.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

namespace {

class Remesher {
 public:
  Remesher(HalfedgeMesh& mesh, const IsotropicRemeshParams& params, IsotropicRemeshReport& report)
      : m_(mesh),
        p_(params),
        r_(report),
        high_(4.0 / 3.0 * params.target_edge_length),
        low_(0.8 * params.target_edge_length) {
    efeature_ = m_.edge_property<uint8_t>("e:remesh_feature", 0);
    vfeature_ = m_.vertex_property<uint8_t>("v:remesh_feature", 0);
    vlocked_ = m_.vertex_property<uint8_t>("v:remesh_locked", 0);
    hint_ = m_.vertex_property<uint32_t>("v:remesh_hint", UINT32_MAX);
    detect_features();
    if (p_.project) {
      surface_ = std::make_unique<TriangleBvh>(m_);
      walk_ = std::make_unique<SurfaceWalk>(m_);
      for (VertexId v : m_.vertices()) hint_[v] = walk_->triangle_at(v.idx());
      std::vector<std::array<Vec3, 3>> segments;
      for (EdgeId e : m_.edges())
        if (efeature_[e]) {
          const Vec3 &a = m_.position(m_.vertex(e, 0)), &b = m_.position(m_.vertex(e, 1));
          segments.push_back({a, b, b});
        }
      if (!segments.empty()) features_ = std::make_unique<TriangleBvh>(segments);
    }
  }
  ~Remesher() {
    m_.remove_edge_property("e:remesh_feature");
    m_.remove_vertex_property("v:remesh_feature");
    m_.remove_vertex_property("v:remesh_locked");
    m_.remove_vertex_property("v:remesh_hint");
  }

  void run(Progress& progress) {
    // The iterations take 3/4 of the bar, the regularization rounds the rest.
    const double n = std::max(1, p_.iterations) / 0.75;
    order_for_locality(m_);  // the input may come in any order
    for (int it = 0; it < p_.iterations; ++it) {
      // Each of the four steps gets a quarter of the iteration's share of the bar.
      auto stage = [&](int k, const char* what) {
        progress.set_range((it + 0.25 * k) / n, (it + 0.25 * (k + 1)) / n);
        progress.step(0, what);
      };
      stage(0, "splitting long edges");
      split_long_edges();
      stage(1, "collapsing short edges");
      collapse_short_edges(progress);
      stage(2, "flipping toward valence 6");
      equalize_valences(progress);
      collapse_irregular_pairs();
      equalize_valences(progress);
      stage(3, "relaxing and projecting");
      tangential_relaxation(progress);
      adapt_length_bounds();
      // Splits append and collapses leave holes: renumbered, the next passes' walks around
      // vertices and their projections read nearby memory.
      order_for_locality(m_);
      if (p_.on_pass) p_.on_pass(it + 1, m_, r_);
    }
    regularize(progress);
    if (p_.iterations > 0) remove_thin_triangles(progress);
    if (p_.on_pass) p_.on_pass(0, m_, r_);
    progress.set_range(0, 1);
    m_.garbage_collection();
  }

 private:
  // Boundary edges and edges sharper than the feature angle; corners where a feature line
  // ends, branches, or turns sharply.
  void detect_features() {
    const double cos_feature = std::cos(p_.feature_angle * M_PI / 180);
    for (EdgeId e : m_.edges()) {
      bool feature = m_.is_boundary(e);
      if (!feature && p_.feature_angle > 0)
        feature = face_normal(m_, m_.face(e, 0)).dot(face_normal(m_, m_.face(e, 1))) < cos_feature;
      if (!feature) continue;
      efeature_[e] = 1;
      vfeature_[m_.vertex(e, 0)] = vfeature_[m_.vertex(e, 1)] = 1;
      ++r_.feature_edges;
    }
    for (VertexId v : m_.vertices()) {
      if (!vfeature_[v]) continue;
      VertexId ends[2];
      int count = 0;
      for (HalfedgeId h : m_.halfedges(v))
        if (efeature_[m_.edge(h)]) {
          if (count < 2) ends[count] = m_.to_vertex(h);
          ++count;
        }
      bool corner = count != 2;
      if (!corner && p_.feature_angle > 0) {
        const Vec3 in = m_.position(v) - m_.position(ends[0]),
                   out = m_.position(ends[1]) - m_.position(v);
        corner = in.dot(out) < cos_feature * in.norm() * out.norm();
      }
      if (corner) {
        vlocked_[v] = 1;
        ++r_.corners;
      }
    }
  }

  void split_long_edges() {
    for (int pass = 0; pass < 10; ++pass) {
      size_t splits = 0;
      serial_chunks(m_.edges_size(), kSerialChunk, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
          const EdgeId e(static_cast<uint32_t>(i));
          if (m_.is_deleted(e) || !(edge_length(m_, e) > high_)) continue;
          const HalfedgeId h = m_.halfedge(e, 0);
          const VertexId b = m_.to_vertex(h);
          const bool feature = efeature_[e] != 0;
          const VertexId v =
              split_edge(m_, e, 0.5 * (m_.position(m_.from_vertex(h)) + m_.position(b)));
          vlocked_[v] = 0;
          vfeature_[v] = feature;
          hint_[v] = hint_[b];  // the midpoint is on a triangle near its ends' ones
          // split_edge leaves e from the old start to v; the other half runs from v to b, and
          // the edges across the faces are new and not features.
          for (HalfedgeId g : m_.halfedges(v))
            efeature_[m_.edge(g)] = feature && (m_.edge(g) == e || m_.to_vertex(g) == b);
          ++splits;
        }
      });
      r_.splits += splits;
      if (splits == 0) break;
    }
  }

  // Whether from(h) may go into to(h): it is free to move there, no edge at to(h) becomes
  // long, no face turns over, and the link condition holds (tested last: it is the dearest,
  // and most short edges that may not go make a long edge).
  bool collapse_allowed(HalfedgeId h) const {
    const VertexId v0 = m_.from_vertex(h), v1 = m_.to_vertex(h);
    if (vlocked_[v0]) return false;
    if (vfeature_[v0] && !efeature_[m_.edge(h)])
      return false;  // features only slide along themselves
    const Vec3& target = m_.position(v1);
    for (HalfedgeId g : m_.halfedges(v0)) {
      const VertexId w = m_.to_vertex(g);
      if (w != v1 && (m_.position(w) - target).squaredNorm() > high_ * high_) return false;
      const FaceId f = m_.face(g);
      if (!f.is_valid() || f == m_.face(h) || f == m_.face(m_.opposite(h))) continue;
      const Vec3 &p1 = m_.position(m_.to_vertex(g)), &p2 = m_.position(m_.to_vertex(m_.next(g)));
      const Vec3 before = (p1 - m_.position(v0)).cross(p2 - m_.position(v0)),
                 after = (p1 - target).cross(p2 - target);
      if (!(before.dot(after) > 0)) return false;
    }
    return is_collapse_ok(m_, h);
  }

  void collapse_short_edges(Progress& progress) {
    // A short edge refused in one pass is tested again only if a collapse since has changed
    // the ring of one of its ends: the tests read nothing else that a collapse changes (it
    // keeps the positions; the faces, links and valences it changes are those of the kept
    // vertex and its ring). Per vertex: 1 + the last pass in which its ring changed.
    std::vector<int> changed(m_.vertices_size(), 0);
    for (int pass = 0; pass < 10; ++pass) {
      size_t collapses = 0;
      serial_chunks(m_.edges_size(), kSerialChunk, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
          if ((i & 0xFFFF) == 0)
            progress.step((pass + double(i) / double(m_.edges_size())) / 10,
                          "collapsing short edges");
          const EdgeId e(static_cast<uint32_t>(i));
          if (m_.is_deleted(e)) continue;
          // Refused last pass, and nothing near it has changed since (the cheaper test first).
          if (pass > 0 && changed[m_.vertex(e, 0).idx()] < pass &&
              changed[m_.vertex(e, 1).idx()] < pass)
            continue;
          if (!(edge_length(m_, e) < low_)) continue;
          // Remove the vertex of lower valence (Botsch and Kobbelt), the other if that one may
          // not go; the second direction is only tested when the first fails.
          const HalfedgeId h01 = m_.halfedge(e, 0), h10 = m_.halfedge(e, 1);
          const bool first01 = m_.valence(m_.from_vertex(h01)) <= m_.valence(m_.from_vertex(h10));
          HalfedgeId h = first01 ? h01 : h10;
          if (!collapse_allowed(h)) {
            h = first01 ? h10 : h01;
            if (!collapse_allowed(h)) continue;
          }
          // The collapse deletes edge(prev(h)) and edge(next(opposite(h))); a feature there
          // passes to the edge of the same triangle that stays.
          if (!m_.is_boundary(h) && efeature_[m_.edge(m_.prev(h))])
            efeature_[m_.edge(m_.next(h))] = 1;
          const HalfedgeId o = m_.opposite(h);
          if (!m_.is_boundary(o) && efeature_[m_.edge(m_.next(o))])
            efeature_[m_.edge(m_.prev(o))] = 1;
          const VertexId kept = m_.to_vertex(h);
          collapse(m_, h);
          ++collapses;
          changed[kept.idx()] = pass + 1;
          for (VertexId w : m_.vertices(kept)) changed[w.idx()] = pass + 1;
        }
      });
      r_.collapses += collapses;
      if (collapses == 0) break;
    }
  }

  // The split and collapse bounds leave the mean edge length anywhere between 4/5 and 4/3 of
  // the target; scaling them by target / mean after each iteration steers the mean to it.
  void adapt_length_bounds() {
    double sum = 0;
    size_t count = 0;
    for (EdgeId e : m_.edges()) {
      sum += edge_length(m_, e);
      ++count;
    }
    if (count == 0 || !(sum > 0)) return;
    const double scale = std::clamp(p_.target_edge_length * double(count) / sum, 0.9, 1.1);
    high_ *= scale;
    low_ *= scale;
  }

  // Collapses (to the midpoint) edges whose removal lowers the valence energy: two valence-5
  // ends next to valence-7 apexes are a pair of dislocations that no flip can remove.
  void collapse_irregular_pairs() {
    // Valences counted once and kept through the collapses: a walk around four vertices for
    // every edge was most of this pass's time.
    std::vector<int> valence(m_.vertices_size(), 0);
    for (VertexId v : m_.vertices()) valence[v.idx()] = int(m_.valence(v));
    auto deviation = [&](VertexId v, int change = 0) {
      return std::abs(valence[v.idx()] + change - (m_.is_boundary(v) ? 4 : 6));
    };
    size_t collapses = 0;
    serial_chunks(m_.edges_size(), kSerialChunk, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const EdgeId e(static_cast<uint32_t>(i));
        if (m_.is_deleted(e) || m_.is_boundary(e) || efeature_[e]) continue;
        const HalfedgeId h = m_.halfedge(e, 0), o = m_.halfedge(e, 1);
        const VertexId a = m_.from_vertex(h), b = m_.to_vertex(h);
        if (vfeature_[a] || vfeature_[b] || m_.is_boundary(a) || m_.is_boundary(b)) continue;
        const VertexId c = m_.to_vertex(m_.next(h)), d = m_.to_vertex(m_.next(o));
        const int before = deviation(a) + deviation(b) + deviation(c) + deviation(d);
        // The merged vertex keeps the neighbours of both ends but a, b, c, d counted once.
        const int after = std::abs(valence[a.idx()] + valence[b.idx()] - 4 - 6) + deviation(c, -1) +
                          deviation(d, -1);
        if (after >= before) continue;
        const Vec3 mid = 0.5 * (m_.position(a) + m_.position(b));
        const Vec3 old_b = m_.position(b);
        m_.position(b) = mid;
        const bool ok = collapse_allowed(h);
        if (!ok) {
          m_.position(b) = old_b;
          continue;
        }
        collapse(m_, h);
        ++collapses;
        // b has the merged ring, c and d lost an edge: b and its ring are counted again.
        valence[b.idx()] = int(m_.valence(b));
        for (VertexId w : m_.vertices(b)) valence[w.idx()] = int(m_.valence(w));
      }
    });
    r_.collapses += collapses;
  }

  void equalize_valences(Progress& progress) {
    FlipParams flips;
    flips.energy = FlipEnergy::Valence;
    flips.locked_edges = &efeature_.vector();
    flips.measure_energy = false;
    // Without garbage collection the mesh may hold deleted edges; flips skip them.
    r_.flips += optimize_flips(m_, flips, progress).flips;
  }

  // Greedy valence flips stop where every irregular vertex is part of a 5-7 pair (a
  // dislocation, in the language of crystals): moving one by a flip leaves the valence energy
  // as it is, so no greedy flip moves it, yet two that meet annihilate. Rounds of random
  // energy-neutral flips let the dislocations wander and meet, each round followed by the
  // greedy flips and a relaxation. With three rounds per iteration, the sphere and the bunny
  // go from 82% and 81% valence-6 vertices to 92% and 91%, the torus from 91% to 96% (two
  // rounds gave 91.5% and 90.4%). A fixed seed makes a link reproduce the same mesh.
  void regularize(Progress& progress) {
    Random random(1);
    const int rounds = 3 * p_.iterations;
    for (int round = 0; round < rounds; ++round) {
      progress.set_range(0.75 + 0.25 * round / rounds, 0.75 + 0.25 * (round + 1) / rounds);
      progress.step(0, "moving irregular vertices together");
      Valences valences(m_);
      serial_chunks(m_.edges_size(), kSerialChunk, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
          const EdgeId e{uint32_t(i)};
          if (m_.is_deleted(e)) continue;
          // Lowering flips always, neutral ones with probability 1/2.
          const int gain = glide_gain(e, valences);
          if (gain > 0 || (gain == 0 && random.uniform() < 0.5)) {
            valences.flip(m_, e);
            flip(m_, e);
            ++r_.flips;
          }
        }
      });
      equalize_valences(progress);
      // Projection every other round: the relaxation stays in the tangent plane.
      tangential_relaxation(progress, round % 2 == 1 || round == rounds - 1);
    }
  }

  // How much flipping e lowers the valence energy, or -1 if it may not flip: only interior,
  // non-feature edges in a nearly flat quad (a flip across a curved one would change the
  // shape), whose flip makes no triangle below kGlideAngle and folds nothing.
  int glide_gain(EdgeId e, const Valences& valences) const {
    constexpr double kGlideAngle = 20;                  // degrees
    const double cos_flat = std::cos(15 * M_PI / 180);  // between the two old faces' normals
    if (m_.is_boundary(e) || efeature_[e]) return -1;
    // All four corners regular: a flip could only make them irregular (the gain is -4).
    const int gain = valences.flip_gain(m_, e);
    if (gain < 0) return -1;
    const HalfedgeId h0 = m_.halfedge(e, 0), h1 = m_.halfedge(e, 1);
    const VertexId a = m_.from_vertex(h0), b = m_.to_vertex(h0), c = m_.to_vertex(m_.next(h0)),
                   d = m_.to_vertex(m_.next(h1));
    const Vec3 &pa = m_.position(a), &pb = m_.position(b), &pc = m_.position(c),
               &pd = m_.position(d);
    if (std::min(triangle_min_angle(pa, pd, pc), triangle_min_angle(pd, pb, pc)) < kGlideAngle)
      return -1;
    if (!flip_keeps_orientation(pa, pb, pc, pd)) return -1;
    const Vec3 n0 = (pb - pa).cross(pc - pa), n1 = (pa - pb).cross(pd - pb);
    if (n0.dot(n1) < cos_flat * n0.norm() * n1.norm()) return -1;
    if (!is_flip_ok(m_, e)) return -1;  // last: it searches c's ring for d
    return gain;
  }

  // Valence flips and collapses can leave a few thin triangles that the last relaxation does
  // not open up (14.5 degrees after 5 iterations on the benchmark's bumpy sphere). The edges of
  // triangles below kThinAngle get Lawson's min-angle flips, within a small bound on how far a
  // flip may move the surface, and a last relaxation evens them out. Valences barely change.
  void remove_thin_triangles(Progress& progress) {
    constexpr double kThinAngle = 25;  // degrees
    std::vector<uint8_t> locked(m_.edges_size(), 1);
    size_t thin = 0;
    for (FaceId f : m_.faces()) {
      const HalfedgeId h = m_.halfedge(f);
      if (!(triangle_min_angle(m_.position(m_.from_vertex(h)), m_.position(m_.to_vertex(h)),
                               m_.position(m_.to_vertex(m_.next(h)))) < kThinAngle))
        continue;
      ++thin;
      for (HalfedgeId g : m_.halfedges(f)) locked[m_.edge(g).idx()] = efeature_[m_.edge(g)];
    }
    if (thin == 0) return;
    FlipParams flips;
    flips.energy = FlipEnergy::MinAngle;
    flips.locked_edges = &locked;
    flips.measure_energy = false;
    flips.max_deviation = 0.05 * p_.target_edge_length;
    r_.flips += optimize_flips(m_, flips, progress).flips;
    tangential_relaxation(progress);
  }

  // Uniform Laplacian relaxation restricted to the tangent plane (Botsch and Kobbelt), then
  // projection onto the input: free vertices onto its surface, feature vertices onto its
  // feature lines.
  void tangential_relaxation(Progress& progress, bool project = true) {
    std::vector<Vec3> moved(m_.vertices_size());
    // Each vertex's move reads the positions before any moves (Jacobi): vertices are
    // independent, so they are shared out to the threads in chunks.
    parallel_for(
        m_.vertices_size(), 4096,
        [&](size_t begin, size_t end) {
          for (size_t i = begin; i < end; ++i) {
            const VertexId v(static_cast<uint32_t>(i));
            if (m_.is_deleted(v)) continue;
            moved[i] = relaxed(v, project);  // writes only v's own hint
          }
        },
        &progress, "relaxing and projecting");
    for (VertexId v : m_.vertices()) m_.position(v) = moved[v.idx()];
  }

  // Where the relaxation takes v: toward its neighbours' centroid within the tangent plane
  // (feature vertices along their feature line), projected onto the input.
  Vec3 relaxed(VertexId v, bool project) {
    const Vec3& p = m_.position(v);
    if (vlocked_[v] || m_.is_isolated(v)) return p;
    Vec3 target = Vec3::Zero();
    if (vfeature_[v]) {
      // Toward the midpoint of its two feature neighbours, along the line through them.
      Vec3 ends[2];
      int count = 0;
      for (HalfedgeId h : m_.halfedges(v))
        if (efeature_[m_.edge(h)] && count < 2) ends[count++] = m_.position(m_.to_vertex(h));
      if (count != 2) return p;
      const Vec3 t = (ends[1] - ends[0]).normalized();
      const Vec3 u = 0.5 * (ends[0] + ends[1]) - p;
      target = p + t * t.dot(u);
    } else {
      // The centroid and the area-weighted normal (the sum of the faces' cross products) in
      // one walk around v.
      double weight = 0;
      Vec3 normal = Vec3::Zero();
      for (HalfedgeId h : m_.halfedges(v)) {
        const Vec3& w = m_.position(m_.to_vertex(h));
        target += w;
        weight += 1;
        if (!m_.is_boundary(h)) normal += (w - p).cross(m_.position(m_.to_vertex(m_.next(h))) - p);
      }
      if (!(weight > 0)) return p;
      const double length = normal.norm();
      if (length > 0) normal /= length;
      const Vec3 u = target / weight - p;
      target = p + u - normal * normal.dot(u);
    }
    if (!p_.project || !project) return target;
    const TriangleBvh* onto = vfeature_[v] && features_ ? features_.get() : surface_.get();
    // The surface is near: the move is tangential and short, from a point on it.
    double bound = 0.5 * p_.target_edge_length;
    SurfaceWalk::Hit walked;
    if (onto == surface_.get()) {
      // A walk from the triangle v was last projected onto settles in a few triangle tests.
      // It may stop at a local minimum of the distance (above a valley of a rough surface),
      // but then no nearer than the distance it stopped at: near enough, that is taken as it
      // is; farther, the BVH looks for anything nearer.
      walked = walk_->closest_from(target, hint_[v]);
      if (walked.converged) {
        const double distance = std::sqrt(walked.distance2);
        if (distance < kWalkTrusted * p_.target_edge_length) {
          hint_[v] = walked.triangle;
          return walked.point;
        }
        bound = std::min(bound, distance);
      }
    }
    // A search within half an edge (or the walk's distance) prunes most of the BVH; the full
    // search is the fallback.
    TriangleBvh::Hit hit = onto->closest_within(target, bound);
    if (hit.triangle == UINT32_MAX && walked.converged) {
      hint_[v] = walked.triangle;
      return walked.point;  // nothing nearer than the walk's point
    }
    if (hit.triangle == UINT32_MAX) hit = onto->closest(target);
    if (onto == surface_.get()) hint_[v] = surface_->face(hit.triangle).idx();  // = the walk's
    return hit.point;
  }

  // A walk's point within this many target edges of the query is taken without a BVH search:
  // a local minimum there is at most that much farther than the nearest point. On rough
  // scans, a bound five times larger gave measurably worse Hausdorff distances.
  static constexpr double kWalkTrusted = 0.01;

  HalfedgeMesh& m_;
  const IsotropicRemeshParams& p_;
  IsotropicRemeshReport& r_;
  double high_, low_;
  EdgeProperty<uint8_t> efeature_;
  VertexProperty<uint8_t> vfeature_, vlocked_;
  // Per vertex, the input triangle it was last projected onto: where its next walk starts.
  VertexProperty<uint32_t> hint_;
  std::unique_ptr<TriangleBvh> surface_, features_;
  std::unique_ptr<SurfaceWalk> walk_;
};

}  // namespace

IsotropicRemeshReport remesh_isotropic(HalfedgeMesh& mesh, const IsotropicRemeshParams& params,
                                       Progress& progress) {
  if (!(params.target_edge_length > 0) || !std::isfinite(params.target_edge_length))
    throw InputError("the target edge length must be a positive number");
  if (params.iterations < 0) throw InputError("the number of iterations must not be negative");
  if (params.feature_angle < 0 || params.feature_angle > 180)
    throw InputError("the feature angle must be in [0, 180]");
  mesh.garbage_collection();
  if (mesh.n_faces() == 0) throw InputError("remeshing needs a mesh with faces");
  if (!mesh.is_triangle_mesh())
    throw InputError("remeshing needs triangles; run mesh.triangulate first");
  // Equilateral triangles of the target edge L cover the area in 4 / sqrt(3) area / L^2.
  const double expected =
      2.31 * surface_area(mesh) / (params.target_edge_length * params.target_edge_length);
  check_memory("remeshing", mesh_bytes(expected),
               "about " + count_text(expected) + " triangles at that edge length",
               "choose a longer edge");
  const bool had_normals = mesh.has_vertex_property("v:normal");
  for (const char* name : {"v:color", "v:texcoord"})
    if (mesh.has_vertex_property(name)) mesh.remove_vertex_property(name);
  if (mesh.get_halfedge_property<Vec2>("h:texcoord")) mesh.remove_halfedge_property("h:texcoord");
  IsotropicRemeshReport report;
  {
    Remesher remesher(mesh, params, report);
    remesher.run(progress);
  }
  if (had_normals) compute_vertex_normals(mesh);
  return report;
}

}  // namespace polylab
