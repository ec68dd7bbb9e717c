#include "core/subdivision/limit.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <string>

#include "core/mesh/measures.h"
#include "core/subdivision/catmull_clark.h"
#include "core/subdivision/loop.h"

namespace polylab {

namespace {

// The one-ring of v as outgoing halfedges, counter-clockwise. For a boundary vertex it runs
// over its faces from one boundary neighbour (ring[0]) to the other (ring.back()).
std::vector<HalfedgeId> ring_of(const HalfedgeMesh& m, VertexId v) {
  std::vector<HalfedgeId> ring;
  HalfedgeId start = m.halfedge(v);
  for (HalfedgeId h : m.halfedges(v))
    if (m.is_boundary(h)) start = h;
  // Turning counter-clockwise from the outgoing boundary halfedge crosses the hole first.
  HalfedgeId h = m.is_boundary(start) ? m.ccw_rotated(start) : start;
  do {
    ring.push_back(h);
    h = m.ccw_rotated(h);
  } while (h != (m.is_boundary(start) ? m.ccw_rotated(start) : start));
  // For a boundary vertex the walk ends with the boundary halfedge itself.
  return ring;
}

Vec3 oriented(const Vec3& n, const Vec3& reference) {
  const Vec3 u = n.norm() > 0 ? n.normalized() : reference.normalized();
  return u.dot(reference) < 0 ? -u : u;
}

// The subdivision matrix S of a boundary vertex with k >= 2 faces, on its ring as it is from
// the first level on (its boundary neighbours are then edge points, regular crease vertices):
// Loop: p, q_0 .. q_k (q_0 and q_k on the boundary); Catmull-Clark: p, q_0 .. q_k, then the
// face diagonals d_0 .. d_{k-1}. The rules are those of loop.cpp and catmull_clark.cpp with a
// smooth boundary.
Eigen::MatrixXd boundary_matrix(LimitScheme scheme, size_t k) {
  const bool loop = scheme == LimitScheme::Loop;
  const size_t n = loop ? k + 2 : 2 * k + 2;
  auto q = [](size_t i) { return 1 + i; };
  auto d = [k](size_t j) { return k + 2 + j; };
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(long(n), long(n));
  auto at = [&](size_t row, size_t column) -> double& { return s(long(row), long(column)); };
  // The vertex: the crease rule of a cubic B-spline.
  at(0, 0) = 0.75, at(0, q(0)) = 0.125, at(0, q(k)) = 0.125;
  for (const size_t end : {size_t(0), k}) {
    if (loop && k != 3) {
      // Hoppe et al. 1994: next to a non-regular crease vertex, 5/8 on the regular end.
      at(q(end), 0) = 0.375, at(q(end), q(end)) = 0.625;
    } else {
      at(q(end), 0) = 0.5, at(q(end), q(end)) = 0.5;
    }
  }
  for (size_t i = 1; i < k; ++i) {
    if (loop) {
      at(q(i), 0) = at(q(i), q(i)) = 0.375;
      at(q(i), q(i - 1)) = at(q(i), q(i + 1)) = 0.125;
    } else {
      // (midpoint + mean of the two face points) / 2; face j is p, q_j, d_j, q_{j+1}.
      at(q(i), 0) += 0.25, at(q(i), q(i)) += 0.25;
      for (const size_t j : {i - 1, i})
        for (const size_t c : {size_t(0), q(j), d(j), q(j + 1)}) at(q(i), c) += 1.0 / 16;
    }
  }
  if (!loop)
    for (size_t j = 0; j < k; ++j)
      for (const size_t c : {size_t(0), q(j), d(j), q(j + 1)}) at(d(j), c) += 0.25;
  return s;
}

struct BoundaryMasks {
  Eigen::VectorXd position, along, across;
};

// The limit and tangent masks of a boundary vertex with k faces: left eigenvectors of S, the
// position's of eigenvalue 1, the tangents' of the largest eigenvalue below 1 among the masks
// that are antisymmetric (along the boundary) or symmetric (across it) in the ring's mirror.
// Splitting by symmetry keeps the two tangents apart when their eigenvalues are equal.
BoundaryMasks boundary_masks(LimitScheme scheme, size_t k) {
  const Eigen::MatrixXd s = boundary_matrix(scheme, k);
  const long n = s.rows();
  const bool loop = scheme == LimitScheme::Loop;
  std::vector<long> mirror(static_cast<size_t>(n));
  mirror[0] = 0;
  for (size_t i = 0; i <= k; ++i) mirror[1 + i] = long(1 + k - i);
  if (!loop)
    for (size_t j = 0; j < k; ++j) mirror[k + 2 + j] = long(k + 2 + (k - 1 - j));
  // Orthonormal bases of the symmetric and the antisymmetric vectors.
  std::vector<Eigen::VectorXd> symmetric, antisymmetric;
  for (long i = 0; i < n; ++i) {
    const long m = mirror[size_t(i)];
    if (m < i) continue;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n), w = Eigen::VectorXd::Zero(n);
    v(i) += 1, v(m) += 1;
    symmetric.push_back(v.normalized());
    if (m != i) {
      w(i) = 1, w(m) = -1;
      antisymmetric.push_back(w.normalized());
    }
  }
  auto basis = [n](const std::vector<Eigen::VectorXd>& vs) {
    Eigen::MatrixXd b(n, long(vs.size()));
    for (size_t c = 0; c < vs.size(); ++c) b.col(long(c)) = vs[c];
    return b;
  };
  // The left eigenvector in the span of b with the largest real eigenvalue below `below`.
  auto top = [&](const Eigen::MatrixXd& b, double below) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(b.transpose() * s.transpose() * b);
    long best = -1;
    for (long i = 0; i < solver.eigenvalues().size(); ++i) {
      const double lambda = solver.eigenvalues()(i).real();
      if (lambda < below && (best < 0 || lambda > solver.eigenvalues()(best).real())) best = i;
    }
    return Eigen::VectorXd(b * solver.eigenvectors().col(best).real());
  };
  const Eigen::MatrixXd sym = basis(symmetric), anti = basis(antisymmetric);
  BoundaryMasks masks;
  masks.position = top(sym, 1 + 1e-9);
  masks.position /= masks.position.sum();
  masks.across = top(sym, 1 - 1e-9);
  masks.along = top(anti, 1 + 1e-9);
  return masks;
}

}  // namespace

LimitResult limit_surface(const HalfedgeMesh& m, LimitScheme scheme) {
  const bool loop = scheme == LimitScheme::Loop;
  for (FaceId f : m.faces())
    if (m.valence(f) != (loop ? 3u : 4u))
      throw InputError(loop ? "the Loop limit needs triangles; face " + std::to_string(f.idx()) +
                                  " is not one: run mesh.triangulate first"
                            : "the Catmull-Clark limit needs quads; face " +
                                  std::to_string(f.idx()) +
                                  " is not one: run subdivide.catmull_clark once first");
  if (m.n_faces() == 0) throw InputError("the limit surface needs a mesh with faces");

  LimitResult out;
  out.positions = m.positions();
  out.normals.assign(m.vertices_size(), Vec3::Zero());
  const std::vector<Vec3> reference = vertex_normals(m);
  // One level of the scheme, for the boundary vertices (old vertices keep their indices).
  bool open = false;
  for (VertexId v : m.vertices()) open = open || (!m.is_isolated(v) && m.is_boundary(v));
  Progress quiet;
  const HalfedgeMesh refined = !open  ? HalfedgeMesh()
                               : loop ? subdivide_loop(m, SubdivisionParams(), quiet)
                                      : subdivide_catmull_clark(m, SubdivisionParams(), quiet);
  std::map<size_t, BoundaryMasks> masks;
  for (VertexId v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const Vec3& p = m.position(v);
    const std::vector<HalfedgeId> ring = ring_of(m, v);
    const size_t n = ring.size();
    auto q = [&](size_t i) -> const Vec3& { return m.position(m.to_vertex(ring[i % n])); };
    if (m.is_boundary(v)) {
      if (n == 2) {
        // A vertex of a single face is a corner of the boundary curve, and stays.
        out.normals[v.idx()] = oriented((q(1) - p).cross(q(0) - p), reference[v.idx()]);
        continue;
      }
      // The masks apply to the ring as it is after one level, when the rules around the vertex
      // no longer change (its boundary neighbours are edge points from then on).
      const std::vector<HalfedgeId> fine_ring = ring_of(refined, v);
      const size_t k = n - 1;
      auto cached = masks.find(k);
      if (cached == masks.end()) cached = masks.emplace(k, boundary_masks(scheme, k)).first;
      const BoundaryMasks& mask = cached->second;
      Vec3 position = mask.position(0) * refined.position(v),
           along = mask.along(0) * refined.position(v),
           across = mask.across(0) * refined.position(v);
      auto add = [&](long i, const Vec3& x) {
        position += mask.position(i) * x, along += mask.along(i) * x, across += mask.across(i) * x;
      };
      for (size_t i = 0; i <= k; ++i)
        add(long(1 + i), refined.position(refined.to_vertex(fine_ring[i])));
      if (!loop)
        for (size_t j = 0; j < k; ++j)
          add(long(k + 2 + j), refined.position(refined.to_vertex(refined.next(fine_ring[j]))));
      out.positions[v.idx()] = position;
      out.normals[v.idx()] = oriented(along.cross(across), reference[v.idx()]);
      continue;
    }
    Vec3 t1 = Vec3::Zero(), t2 = Vec3::Zero();
    if (loop) {
      const double beta = loop_beta(n);
      const double gamma = 1 / (double(n) + 3 / (8 * beta));
      Vec3 sum = Vec3::Zero();
      for (size_t i = 0; i < n; ++i) {
        sum += q(i);
        const double angle = 2 * M_PI * double(i) / double(n);
        t1 += std::cos(angle) * q(i);
        t2 += std::sin(angle) * q(i);
      }
      out.positions[v.idx()] = (1 - double(n) * gamma) * p + gamma * sum;
    } else {
      // Edge neighbours e_i and, in the quad between e_i and e_{i+1}, the diagonal d_i.
      Vec3 edges = Vec3::Zero(), diagonals = Vec3::Zero();
      const double a =
          1 + std::cos(2 * M_PI / double(n)) +
          std::cos(M_PI / double(n)) * std::sqrt(2 * (9 + std::cos(2 * M_PI / double(n))));
      for (size_t i = 0; i < n; ++i) {
        // ring[i] goes v -> e_i; the face to its left is the quad (v, e_i, d_i, e_{i+1}).
        const Vec3& d = m.position(m.to_vertex(m.next(ring[i])));
        edges += q(i);
        diagonals += d;
        const double c0 = std::cos(2 * M_PI * double(i) / double(n));
        const double c1 = std::cos(2 * M_PI * double(i + 1) / double(n));
        const double s0 = std::sin(2 * M_PI * double(i) / double(n));
        const double s1 = std::sin(2 * M_PI * double(i + 1) / double(n));
        t1 += a * c0 * q(i) + (c0 + c1) * d;
        t2 += a * s0 * q(i) + (s0 + s1) * d;
      }
      const double nn = double(n);
      out.positions[v.idx()] = (nn * nn * p + 4 * edges + diagonals) / (nn * (nn + 5));
    }
    out.normals[v.idx()] = oriented(t1.cross(t2), reference[v.idx()]);
  }
  return out;
}

}  // namespace polylab
