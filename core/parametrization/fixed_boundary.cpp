#include "core/parametrization/fixed_boundary.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "core/parametrization/chart_geometry.h"

namespace polylab {

namespace {

// Positions on the boundary shape by arc length.
std::vector<Vec2> boundary_positions(const HalfedgeMesh& disc, const std::vector<VertexId>& loop,
                                     BoundaryShape shape) {
  const size_t n = loop.size();
  std::vector<double> t(n + 1, 0.0);  // cumulative length, t[n] = total
  for (size_t i = 0; i < n; ++i)
    t[i + 1] = t[i] + (disc.position(loop[(i + 1) % n]) - disc.position(loop[i])).norm();
  const double total = t[n];
  std::vector<Vec2> out(n);
  if (shape == BoundaryShape::Circle) {
    for (size_t i = 0; i < n; ++i) {
      const double angle = 2 * M_PI * t[i] / total;
      out[i] = Vec2(0.5 + 0.5 * std::cos(angle), 0.5 + 0.5 * std::sin(angle));
    }
    return out;
  }
  // The square: its first corner at the sharpest boundary vertex, the others at the vertices
  // nearest to quarters of the length (distinct, in order), each side filled by arc length.
  if (n < 4) throw InputError("a square boundary needs at least 4 boundary vertices");
  size_t sharpest = 0;
  double smallest_angle = INFINITY;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = disc.position(loop[(i + n - 1) % n]) - disc.position(loop[i]);
    const Vec3 b = disc.position(loop[(i + 1) % n]) - disc.position(loop[i]);
    const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
    if (angle < smallest_angle - 1e-9) smallest_angle = angle, sharpest = i;
  }
  if (sharpest != 0) {
    std::vector<VertexId> rotated(loop.begin() + long(sharpest), loop.end());
    rotated.insert(rotated.end(), loop.begin(), loop.begin() + long(sharpest));
    std::vector<Vec2> placed = boundary_positions(disc, rotated, shape);
    std::rotate(placed.rbegin(), placed.rbegin() + long(sharpest), placed.rend());
    return placed;
  }
  size_t corner[5];
  corner[0] = 0;
  for (int k = 1; k < 4; ++k) {
    size_t best = corner[k - 1] + 1;
    for (size_t i = best; i + (4 - size_t(k)) <= n; ++i)
      if (std::abs(t[i] - k * total / 4) < std::abs(t[best] - k * total / 4)) best = i;
    corner[k] = best;
  }
  corner[4] = n;
  const Vec2 square[5] = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1), Vec2(0, 0)};
  for (int k = 0; k < 4; ++k) {
    const double t0 = t[corner[k]], t1 = t[corner[k + 1]];
    for (size_t i = corner[k]; i < corner[k + 1]; ++i) {
      const double s = t1 > t0 ? (t[i] - t0) / (t1 - t0) : 0.0;
      out[i] = (1 - s) * square[k] + s * square[k + 1];
    }
  }
  return out;
}

}  // namespace

std::vector<Vec2> flatten_fixed_boundary(const HalfedgeMesh& disc,
                                         const FixedBoundaryParams& params, Progress& progress) {
  require_flattenable(disc);
  const std::vector<VertexId> loop = disc_boundary(disc);
  const size_t nv = disc.vertices_size();
  std::vector<Vec2> uv(nv, Vec2::Zero());
  std::vector<int> unknown(nv, -1);
  {
    const std::vector<Vec2> fixed = boundary_positions(disc, loop, params.boundary);
    for (size_t i = 0; i < loop.size(); ++i) uv[loop[i].idx()] = fixed[i];
    std::vector<char> on_boundary(nv, 0);
    for (VertexId v : loop) on_boundary[v.idx()] = 1;
    int n = 0;
    for (VertexId v : disc.vertices())
      if (!on_boundary[v.idx()]) unknown[v.idx()] = n++;
  }
  int n = 0;
  for (int u : unknown) n = std::max(n, u + 1);
  progress.step(0.1, "assembling weights");

  // Weight w_ij of neighbour j in the average at vertex i, accumulated corner by corner.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  std::vector<double> diagonal(size_t(n), 0.0);
  auto add = [&](VertexId i, VertexId j, double w) {
    const int ui = unknown[i.idx()];
    if (ui < 0) return;
    diagonal[size_t(ui)] += w;
    const int uj = unknown[j.idx()];
    if (uj >= 0)
      entries.emplace_back(ui, uj, -w);
    else
      rhs.row(ui) += w * uv[j.idx()].transpose();
  };
  for (FaceId f : disc.faces()) {
    const auto v = triangle_vertices(disc, f);
    const Vec3 p[3] = {disc.position(v[0]), disc.position(v[1]), disc.position(v[2])};
    for (int k = 0; k < 3; ++k) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;  // corner k, its edges to i and j
      const Vec3 a = p[i] - p[k], b = p[j] - p[k];
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
      switch (params.weights) {
        case FlatteningWeights::Uniform:  // each interior edge is seen from two faces
          add(v[k], v[i], 0.5);
          add(v[k], v[j], 0.5);
          break;
        case FlatteningWeights::MeanValue: {
          const double t = std::tan(angle / 2);
          add(v[k], v[i], t / a.norm());
          add(v[k], v[j], t / b.norm());
          break;
        }
        case FlatteningWeights::Cotangent: {  // the angle at k weighs the opposite edge i-j
          const double c = 0.5 / std::tan(angle);
          add(v[i], v[j], c);
          add(v[j], v[i], c);
          break;
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal[size_t(i)]);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  progress.step(0.3, "solving");
  Eigen::MatrixX2d x;
  if (n > 0) {
    if (params.weights == FlatteningWeights::MeanValue) {
      Eigen::SparseLU<Eigen::SparseMatrix<double>> solver;
      solver.compute(A);
      if (solver.info() != Eigen::Success)
        throw Error("mean-value flattening: the sparse LU factorization failed");
      x = solver.solve(rhs);
    } else {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
      solver.compute(A);
      if (solver.info() != Eigen::Success)
        throw Error("fixed-boundary flattening: the sparse factorization failed");
      x = solver.solve(rhs);
    }
  }
  for (VertexId v : disc.vertices())
    if (unknown[v.idx()] >= 0) uv[v.idx()] = x.row(unknown[v.idx()]).transpose();
  finish_flattening(disc, uv, "fixed-boundary flattening");
  progress.step(1.0, "solving");
  return uv;
}

}  // namespace polylab
