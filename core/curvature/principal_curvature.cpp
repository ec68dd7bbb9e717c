#include "core/curvature/principal_curvature.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "core/mesh/laplacian.h"
#include "core/mesh/measures.h"
#include "core/parallel/parallel_for.h"

namespace polylab {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double shape_index(double k_max, double k_min) {
  if (k_max == k_min) return k_max > 0 ? 1.0 : k_max < 0 ? -1.0 : 0.0;
  return (2.0 / M_PI) * std::atan((k_max + k_min) / (k_max - k_min));
}

double curvedness(double k_max, double k_min) {
  return std::sqrt(0.5 * (k_max * k_max + k_min * k_min));
}

namespace {

// The principal curvatures at v from a quadric height field z(x, y) fitted over its ring, in
// the tangent frame of its normal nv (Goldfeather and Interrante 2004); v's entries of `out`
// stay as they are where the fit is degenerate.
void fit_quadric(const std::vector<Vec3>& p, uint32_t v, const std::vector<uint32_t>& ring,
                 const Vec3& nv, PrincipalCurvatures& out) {
  const Vec3 u = nv.unitOrthogonal(), w = nv.cross(u);
  double scale = 0;
  for (uint32_t q : ring) scale += (p[q] - p[v]).norm();
  scale /= double(ring.size());
  if (!(scale > 0)) return;
  // Normal equations of the fit in coordinates scaled by the ring's size (for conditioning).
  Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
  for (uint32_t q : ring) {
    const Vec3 d = (p[q] - p[v]) / scale;
    const double x = d.dot(u), y = d.dot(w), z = d.dot(nv);
    Eigen::Matrix<double, 5, 1> row;
    row << x * x, x * y, y * y, x, y;
    ata += row * row.transpose();
    atb += row * z;
  }
  Eigen::LDLT<Eigen::Matrix<double, 5, 5>> solver(ata);
  if (solver.info() != Eigen::Success || solver.rcond() < 1e-12) return;
  const Eigen::Matrix<double, 5, 1> c = solver.solve(atb);
  // Derivatives of z(x, y) at the origin, back in model units.
  const double fx = c[3], fy = c[4];
  const double fxx = 2 * c[0] / scale, fxy = c[1] / scale, fyy = 2 * c[2] / scale;
  const double g = std::sqrt(1 + fx * fx + fy * fy);
  Eigen::Matrix2d first, second;
  first << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
  second << fxx / g, fxy / g, fxy / g, fyy / g;
  // Shape operator -I^-1 II: negated so surfaces curving away from the normal are positive.
  const Eigen::Matrix2d shape = -first.inverse() * second;
  Eigen::EigenSolver<Eigen::Matrix2d> eigen(shape);
  const Eigen::Vector2d values = eigen.eigenvalues().real();
  const Eigen::Matrix2d vectors = eigen.eigenvectors().real();
  const int i_max = values[0] >= values[1] ? 0 : 1, i_min = 1 - i_max;
  auto tangent = [&](const Eigen::Vector2d& t) {
    // The graph's tangent (1, 0, fx) and (0, 1, fy) in model space.
    const Vec3 d = t[0] * (u + fx * nv) + t[1] * (w + fy * nv);
    const double len = d.norm();
    return len > 0 ? Vec3(d / len) : Vec3::Zero();
  };
  out.k_max[v] = values[i_max];
  out.k_min[v] = values[i_min];
  out.direction_max[v] = tangent(vectors.col(i_max));
  out.direction_min[v] = tangent(vectors.col(i_min));
}

}  // namespace

PrincipalCurvatures principal_curvatures(const HalfedgeMesh& mesh,
                                         const PrincipalCurvatureParams& params,
                                         Progress& progress) {
  if (params.ring < 1 || params.ring > 5) throw InputError("ring must be between 1 and 5");
  const size_t n = mesh.vertices_size();
  PrincipalCurvatures out;
  out.k_max.assign(n, kNaN);
  out.k_min.assign(n, kNaN);
  out.direction_max.assign(n, Vec3::Zero());
  out.direction_min.assign(n, Vec3::Zero());
  const std::vector<Vec3> normals = vertex_normals(mesh, NormalWeighting::Angle);
  const VertexAdjacency adjacency = vertex_adjacency(mesh);
  const std::vector<Vec3>& p = mesh.positions();

  // Each vertex's fit is its own: vertices run in parallel, in at most 16 chunks (fixed by n)
  // so that each chunk's `stamp`, which marks the vertices its breadth-first ring search has
  // visited without clearing, costs little next to its fits.
  parallel_for(
      n, std::max<size_t>(8192, (n + 15) / 16),
      [&](size_t first, size_t last) {
        std::vector<uint32_t> stamp(n, UINT32_MAX), ring, frontier, next;
        for (uint32_t v = uint32_t(first); v < last; ++v) {
          if (mesh.is_deleted(VertexId(v)) || normals[v].squaredNorm() == 0) continue;
          ring.clear();
          frontier.assign(1, v);
          stamp[v] = v;
          for (int r = 0; r < params.ring; ++r) {
            next.clear();
            for (uint32_t f : frontier)
              for (uint32_t k = adjacency.offset[f]; k < adjacency.offset[f + 1]; ++k) {
                const uint32_t w = adjacency.neighbor[k];
                if (stamp[w] == v) continue;
                stamp[w] = v;
                next.push_back(w);
                ring.push_back(w);
              }
            frontier.swap(next);
          }
          // A ring-1 neighbourhood of a valence-4 vertex has too few points for 5 unknowns; widen.
          if (ring.size() < 5) continue;

          fit_quadric(p, v, ring, normals[v], out);
        }
      },
      &progress, "fitting quadrics");
  return out;
}

}  // namespace polylab
