#include "core/parametrization/lscm.h"

#include <Eigen/SparseCholesky>
#include <cmath>

#include "core/parametrization/chart_geometry.h"

namespace polylab {

namespace {

VertexId farthest_from(const HalfedgeMesh& disc, const std::vector<VertexId>& candidates,
                       VertexId from) {
  VertexId best = candidates[0];
  double best_distance = -1;
  for (VertexId v : candidates) {
    const double d = (disc.position(v) - disc.position(from)).squaredNorm();
    if (d > best_distance) best = v, best_distance = d;
  }
  return best;
}

}  // namespace

std::vector<Vec2> flatten_lscm(const HalfedgeMesh& disc, Progress& progress) {
  require_flattenable(disc);
  const std::vector<VertexId> loop = disc_boundary(disc);
  const size_t nv = disc.vertices_size();
  const VertexId pin0 = farthest_from(disc, loop, loop[0]);
  const VertexId pin1 = farthest_from(disc, loop, pin0);
  std::vector<Vec2> uv(nv, Vec2::Zero());
  uv[pin1.idx()] = Vec2((disc.position(pin1) - disc.position(pin0)).norm(), 0);

  // Unknowns: u of every free vertex, then v of every free vertex.
  std::vector<int> unknown(nv, -1);
  int n = 0;
  for (VertexId v : disc.vertices())
    if (v != pin0 && v != pin1) unknown[v.idx()] = n++;
  auto index = [&](VertexId v, int coordinate) {  // -1 for a pinned value
    const int u = unknown[v.idx()];
    return u < 0 ? -1 : u + coordinate * n;
  };
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
  // Adds m * x_a * x_b to the energy's Hessian (both symmetric entries of a != b).
  auto add = [&](VertexId va, int ca, VertexId vb, int cb, double m) {
    const int a = index(va, ca), b = index(vb, cb);
    const double xa = uv[va.idx()][ca], xb = uv[vb.idx()][cb];
    if (a >= 0 && b >= 0) {
      entries.emplace_back(a, b, m);
      entries.emplace_back(b, a, m);
    } else if (a >= 0) {
      rhs[a] -= m * xb;
    } else if (b >= 0) {
      rhs[b] -= m * xa;
    }
  };
  auto add_diagonal = [&](VertexId v, int c, double m) {
    if (const int a = index(v, c); a >= 0) entries.emplace_back(a, a, m);
  };
  progress.step(0.1, "assembling the conformal energy");
  // Dirichlet energy: per edge opposite a corner of angle t, cot(t)/2 * |x_i - x_j|^2 / 2 for
  // u and for v; its Hessian has cot(t)/2 on the diagonal and -cot(t)/2 off it.
  for (FaceId f : disc.faces()) {
    const auto v = triangle_vertices(disc, f);
    for (int k = 0; k < 3; ++k) {
      const VertexId vi = v[(k + 1) % 3], vj = v[(k + 2) % 3];
      const Vec3 a = disc.position(vi) - disc.position(v[k]),
                 b = disc.position(vj) - disc.position(v[k]);
      const double w = 0.5 * a.dot(b) / a.cross(b).norm();  // cot(angle at k) / 2
      for (int c = 0; c < 2; ++c) {
        add_diagonal(vi, c, w);
        add_diagonal(vj, c, w);
        add(vi, c, vj, c, -w);
      }
    }
  }
  // Minus the signed area of the image, 1/2 sum over boundary edges i->j (counter-clockwise)
  // of u_i v_j - u_j v_i.
  for (size_t k = 0; k < loop.size(); ++k) {
    const VertexId vi = loop[k], vj = loop[(k + 1) % loop.size()];
    add(vi, 0, vj, 1, -0.5);
    add(vj, 0, vi, 1, 0.5);
  }
  Eigen::SparseMatrix<double> A(2 * n, 2 * n);
  A.setFromTriplets(entries.begin(), entries.end());
  progress.step(0.3, "solving");
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  solver.compute(A);
  if (solver.info() != Eigen::Success) throw Error("LSCM: the sparse factorization failed");
  const Eigen::VectorXd x = solver.solve(rhs);
  for (VertexId v : disc.vertices())
    if (const int u = unknown[v.idx()]; u >= 0) uv[v.idx()] = Vec2(x[u], x[u + n]);
  finish_flattening(disc, uv, "LSCM");
  progress.step(1.0, "solving");
  return uv;
}

}  // namespace polylab
