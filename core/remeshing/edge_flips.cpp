#include "core/remeshing/edge_flips.h"

#include <cmath>
#include <memory>

#include "core/measures/quality.h"
#include "core/mesh/measures.h"
#include "core/mesh/operators.h"
#include "core/spatial/triangle_bvh.h"

namespace polylab {

namespace {

// The two triangles of an interior edge a-b: (a, b, c) and (b, a, d). After a flip they are
// (a, d, c) and (d, b, c).
struct Quad {
  VertexId a, b, c, d;
};

Quad quad_of(const HalfedgeMesh& m, EdgeId e) {
  const HalfedgeId h0 = m.halfedge(e, 0), h1 = m.halfedge(e, 1);
  return {m.from_vertex(h0), m.to_vertex(h0), m.to_vertex(m.next(h0)), m.to_vertex(m.next(h1))};
}

double angle_between(const Vec3& n0, const Vec3& n1) {
  return std::atan2(n0.cross(n1).norm(), n0.dot(n1));
}

// The dihedral angle across the edge of halfedge h (whose face normal is n), against the face
// on the other side; 0 on the boundary.
double outer_dihedral(const HalfedgeMesh& m, HalfedgeId h, const Vec3& n) {
  const HalfedgeId o = m.opposite(h);
  if (m.is_boundary(o)) return 0;
  return angle_between(n, face_normal(m, m.face(o)));
}

class FlipOptimizer {
 public:
  FlipOptimizer(HalfedgeMesh& mesh, const FlipParams& params) : m_(mesh), p_(params) {
    if (std::isfinite(p_.max_deviation)) reference_ = std::make_unique<TriangleBvh>(mesh);
    if (p_.energy == FlipEnergy::Valence) valences_ = std::make_unique<Valences>(mesh);
  }

  size_t run(Progress& progress) {
    std::vector<uint32_t> queue;
    std::vector<uint8_t> queued(m_.edges_size(), 0);
    for (EdgeId e : m_.edges()) {
      queue.push_back(e.idx());
      queued[e.idx()] = 1;
    }
    const size_t max_flips = p_.max_flips ? p_.max_flips : 50 * m_.n_edges();
    size_t flips = 0, visited = 0;
    // A stack serves as the queue: flips stay local, so the neighbourhood is still in cache.
    while (!queue.empty() && flips < max_flips) {
      if ((++visited & 0xFFF) == 0)
        progress.step(double(visited) / double(visited + queue.size()), "flipping edges");
      const EdgeId e(queue.back());
      queue.pop_back();
      queued[e.idx()] = 0;
      if (!improves(e)) continue;
      const Quad q = quad_of(m_, e);
      if (p_.on_flip) p_.on_flip(e);
      if (valences_) valences_->flip(m_, e);
      flip(m_, e);
      ++flips;
      auto push = [&](EdgeId x) {
        if (!queued[x.idx()]) {
          queued[x.idx()] = 1;
          queue.push_back(x.idx());
        }
      };
      if (p_.energy == FlipEnergy::Valence) {
        // Valences of all four corners changed: every edge at them may want to flip now.
        for (VertexId v : {q.a, q.b, q.c, q.d})
          for (HalfedgeId h : m_.halfedges(v)) push(m_.edge(h));
      } else {
        for (HalfedgeId h : m_.halfedges(m_.face(m_.halfedge(e, 0)))) push(m_.edge(h));
        for (HalfedgeId h : m_.halfedges(m_.face(m_.halfedge(e, 1)))) push(m_.edge(h));
      }
    }
    return flips;
  }

 private:
  bool improves(EdgeId e) const {
    if (m_.is_deleted(e) || m_.is_boundary(e) || (p_.locked_edges && (*p_.locked_edges)[e.idx()]))
      return false;
    const Quad q = quad_of(m_, e);
    const Vec3 &a = m_.position(q.a), &b = m_.position(q.b), &c = m_.position(q.c),
               &d = m_.position(q.d);
    if (!better(e, a, b, c, d)) return false;
    if (!flip_keeps_orientation(a, b, c, d)) return false;
    // Topology after the cheap tests: it searches a ring for the new edge.
    if (!is_flip_ok(m_, e)) return false;
    if (reference_) {
      const double bound = p_.max_deviation;
      for (const Vec3& x :
           {Vec3(0.25 * c + 0.75 * d), Vec3(0.5 * (c + d)), Vec3(0.75 * c + 0.25 * d),
            Vec3((a + c + d) / 3), Vec3((b + c + d) / 3)})
        if (!(reference_->closest_within(x, bound).distance <= bound)) return false;
    }
    return true;
  }

  // Whether flipping e lowers the energy: strictly, so that the optimization terminates.
  bool better(EdgeId e, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) const {
    switch (p_.energy) {
      case FlipEnergy::MinAngle: {
        const double before = std::min(triangle_min_angle(a, b, c), triangle_min_angle(b, a, d));
        const double after = std::min(triangle_min_angle(a, d, c), triangle_min_angle(d, b, c));
        return after > before + 1e-9;
      }
      case FlipEnergy::Valence:
        return valences_->flip_gain(m_, e) > 0;
      case FlipEnergy::Dihedral: {
        // The flipped edge and the four around the quad; the faces outside do not change.
        const HalfedgeId h0 = m_.halfedge(e, 0), h1 = m_.halfedge(e, 1);
        const HalfedgeId bc = m_.next(h0), ca = m_.next(bc), ad = m_.next(h1), db = m_.next(ad);
        const Vec3 n0 = (b - a).cross(c - a).normalized(), n1 = (a - b).cross(d - b).normalized();
        const Vec3 m0 = (d - a).cross(c - a).normalized(), m1 = (b - d).cross(c - d).normalized();
        auto sq = [](double x) { return x * x; };
        const double before = sq(angle_between(n0, n1)) + sq(outer_dihedral(m_, bc, n0)) +
                              sq(outer_dihedral(m_, ca, n0)) + sq(outer_dihedral(m_, ad, n1)) +
                              sq(outer_dihedral(m_, db, n1));
        // After: c-a and a-d lie in (a, d, c); b-c and d-b in (d, b, c).
        const double after = sq(angle_between(m0, m1)) + sq(outer_dihedral(m_, ca, m0)) +
                             sq(outer_dihedral(m_, ad, m0)) + sq(outer_dihedral(m_, bc, m1)) +
                             sq(outer_dihedral(m_, db, m1));
        return after < before - 1e-12;
      }
    }
    return false;
  }

  HalfedgeMesh& m_;
  const FlipParams& p_;
  std::unique_ptr<TriangleBvh> reference_;
  std::unique_ptr<Valences> valences_;  // for the valence energy
};

}  // namespace

int valence_deviation(const HalfedgeMesh& mesh, VertexId v, int change) {
  return std::abs(int(mesh.valence(v)) + change - (mesh.is_boundary(v) ? 4 : 6));
}

bool flip_keeps_orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 old0 = (b - a).cross(c - a), old1 = (a - b).cross(d - b);
  const Vec3 new0 = (d - a).cross(c - a), new1 = (b - d).cross(c - d);
  const double scale = std::max({(a - b).squaredNorm(), (c - d).squaredNorm()});
  if (!(new0.norm() > 1e-12 * scale) || !(new1.norm() > 1e-12 * scale)) return false;
  for (const Vec3& n : {new0, new1})
    if (!(n.dot(old0) > 0) || !(n.dot(old1) > 0)) return false;
  return true;
}

Valences::Valences(const HalfedgeMesh& mesh) : deviation_(mesh.vertices_size(), 0) {
  // One sequential pass over the edges (each counts at both ends) instead of a walk around
  // every vertex; the target as a vertex's is_boundary gives it, which flips do not change.
  for (EdgeId e : mesh.edges())
    ++deviation_[mesh.vertex(e, 0).idx()], ++deviation_[mesh.vertex(e, 1).idx()];
  for (VertexId v : mesh.vertices()) deviation_[v.idx()] -= mesh.is_boundary(v) ? 4 : 6;
}

int Valences::flip_gain(const HalfedgeMesh& mesh, EdgeId e) const {
  const Quad q = quad_of(mesh, e);
  int gain = 0;
  for (const auto& [v, change] : {std::pair{q.a, -1}, {q.b, -1}, {q.c, 1}, {q.d, 1}}) {
    const int deviation = deviation_[v.idx()];
    gain += std::abs(deviation) - std::abs(deviation + change);
  }
  return gain;
}

void Valences::flip(const HalfedgeMesh& mesh, EdgeId e) {
  const Quad q = quad_of(mesh, e);
  --deviation_[q.a.idx()], --deviation_[q.b.idx()], ++deviation_[q.c.idx()],
      ++deviation_[q.d.idx()];
}

double flip_energy(const HalfedgeMesh& mesh, FlipEnergy energy) {
  switch (energy) {
    case FlipEnergy::MinAngle: {
      double worst = 180;
      for (FaceId f : mesh.faces()) {
        const HalfedgeId h = mesh.halfedge(f);
        worst = std::min(worst, triangle_min_angle(mesh.position(mesh.from_vertex(h)),
                                                   mesh.position(mesh.to_vertex(h)),
                                                   mesh.position(mesh.to_vertex(mesh.next(h)))));
      }
      return worst;
    }
    case FlipEnergy::Valence: {
      double sum = 0;
      for (VertexId v : mesh.vertices())
        if (!mesh.is_isolated(v)) sum += valence_deviation(mesh, v, 0);
      return sum;
    }
    case FlipEnergy::Dihedral: {
      double sum = 0;
      for (EdgeId e : mesh.edges()) {
        if (mesh.is_boundary(e)) continue;
        const double angle =
            angle_between(face_normal(mesh, mesh.face(e, 0)), face_normal(mesh, mesh.face(e, 1)));
        sum += angle * angle;
      }
      return sum;
    }
  }
  return 0;
}

FlipReport optimize_flips(HalfedgeMesh& mesh, const FlipParams& params, Progress& progress) {
  if (!mesh.is_triangle_mesh())
    throw InputError("edge flips need triangles; run mesh.triangulate first");
  if (!(params.max_deviation >= 0)) throw InputError("the deviation bound must not be negative");
  if (params.locked_edges && params.locked_edges->size() < mesh.edges_size())
    throw InputError("the locked-edge mask must have one entry per edge");
  FlipReport report;
  if (params.measure_energy) report.energy_before = flip_energy(mesh, params.energy);
  FlipOptimizer optimizer(mesh, params);
  report.flips = optimizer.run(progress);
  if (params.measure_energy) report.energy_after = flip_energy(mesh, params.energy);
  return report;
}

}  // namespace polylab
