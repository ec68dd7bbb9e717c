#include "core/parametrization/arap.h"

#include <Eigen/SparseCholesky>
#include <array>
#include <cmath>

#include "core/parametrization/chart_geometry.h"

namespace polylab {

std::vector<Vec2> flatten_arap(const HalfedgeMesh& disc, std::vector<Vec2> initial,
                               const ArapParams& params, Progress& progress, ArapReport* report) {
  require_flattenable(disc);
  const size_t nv = disc.vertices_size();
  if (initial.size() != nv) throw InputError("ARAP: the initial map needs one UV per vertex");
  const size_t nf = disc.faces_size();

  // Each triangle isometrically in its plane, and the cotangent of each corner's angle
  // (weighting the opposite edge).
  std::vector<std::array<Vec2, 3>> rest(nf);
  std::vector<std::array<double, 3>> cot(nf);
  std::vector<std::array<VertexId, 3>> corners(nf);
  double area3d = 0, area_uv = 0;
  for (FaceId f : disc.faces()) {
    const auto v = triangle_vertices(disc, f);
    corners[f.idx()] = v;
    rest[f.idx()] = planar_triangle(disc.position(v[0]), disc.position(v[1]), disc.position(v[2]));
    const auto& x = rest[f.idx()];
    for (int k = 0; k < 3; ++k) {
      const Vec2 a = x[(k + 1) % 3] - x[k], b = x[(k + 2) % 3] - x[k];
      cot[f.idx()][k] = a.dot(b) / std::abs(a.x() * b.y() - a.y() * b.x());
    }
    area3d += 0.5 * signed_area2(x[0], x[1], x[2]);
    area_uv += 0.5 * signed_area2(initial[v[0].idx()], initial[v[1].idx()], initial[v[2].idx()]);
  }
  // ARAP is not scale invariant: start at the surface's size.
  if (area_uv != 0) {
    const double s = std::sqrt(area3d / std::abs(area_uv));
    for (Vec2& p : initial) p *= s;
  }
  std::vector<Vec2> uv = std::move(initial);

  // The global step's matrix: the cotangent Laplacian with vertex 0 pinned.
  const VertexId pinned(0);
  std::vector<int> unknown(nv, -1);
  int n = 0;
  for (VertexId v : disc.vertices())
    if (v != pinned) unknown[v.idx()] = n++;
  {
    std::vector<Eigen::Triplet<double>> entries;
    for (size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const VertexId vi = corners[f][(k + 1) % 3], vj = corners[f][(k + 2) % 3];
        const double w = cot[f][k];
        const int i = unknown[vi.idx()], j = unknown[vj.idx()];
        if (i >= 0) entries.emplace_back(i, i, w);
        if (j >= 0) entries.emplace_back(j, j, w);
        if (i >= 0 && j >= 0) {
          entries.emplace_back(i, j, -w);
          entries.emplace_back(j, i, -w);
        }
      }
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(entries.begin(), entries.end());
    progress.step(0.05, "factorizing");
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    solver.compute(L);
    if (solver.info() != Eigen::Success) throw Error("ARAP: the sparse factorization failed");

    std::vector<Eigen::Matrix2d> rotation(nf);
    // The local step: the rotation closest to each triangle's map (the polar factor of the
    // cot-weighted cross-covariance, in closed form for 2x2), and the energy of the map.
    auto fit_rotations = [&]() {
      double energy = 0;
      for (size_t f = 0; f < nf; ++f) {
        Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
        for (int k = 0; k < 3; ++k) {
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          const Vec2 du = uv[corners[f][i].idx()] - uv[corners[f][j].idx()];
          const Vec2 dx = rest[f][i] - rest[f][j];
          S += cot[f][k] * du * dx.transpose();
        }
        const double angle = std::atan2(S(1, 0) - S(0, 1), S(0, 0) + S(1, 1));
        const double c = std::cos(angle), s = std::sin(angle);
        rotation[f] << c, -s, s, c;
        for (int k = 0; k < 3; ++k) {
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          const Vec2 du = uv[corners[f][i].idx()] - uv[corners[f][j].idx()];
          energy += 0.5 * cot[f][k] * (du - rotation[f] * (rest[f][i] - rest[f][j])).squaredNorm();
        }
      }
      return energy;
    };
    double energy = fit_rotations();
    if (report) report->energy_before = energy;
    Eigen::MatrixX2d rhs(n, 2);
    for (int it = 0; it < params.iterations; ++it) {
      progress.step(0.05 + 0.95 * it / params.iterations, "local/global iterations");
      // The global step: L u = sum over triangles of cot * R (x_i - x_j), the pin moved right.
      rhs.setZero();
      for (size_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) {
          const int a = (k + 1) % 3, b = (k + 2) % 3;
          const VertexId vi = corners[f][a], vj = corners[f][b];
          const Vec2 g = cot[f][k] * (rotation[f] * (rest[f][a] - rest[f][b]));
          const int i = unknown[vi.idx()], j = unknown[vj.idx()];
          if (i >= 0) rhs.row(i) += g.transpose();
          if (j >= 0) rhs.row(j) -= g.transpose();
          if (i >= 0 && j < 0) rhs.row(i) += cot[f][k] * uv[vj.idx()].transpose();
          if (j >= 0 && i < 0) rhs.row(j) += cot[f][k] * uv[vi.idx()].transpose();
        }
      const Eigen::MatrixX2d x = solver.solve(rhs);
      for (VertexId v : disc.vertices())
        if (const int u = unknown[v.idx()]; u >= 0) uv[v.idx()] = x.row(u).transpose();
      energy = fit_rotations();
      if (report) {
        report->iterations = it + 1;
        report->energy_per_iteration.push_back(energy);
      }
    }
    if (report) report->energy_after = energy;
  }
  finish_flattening(disc, uv, "ARAP");
  progress.step(1.0, "local/global iterations");
  return uv;
}

}  // namespace polylab
