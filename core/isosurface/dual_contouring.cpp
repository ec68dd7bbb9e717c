#include "core/isosurface/dual_contouring.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <unordered_map>

#include "core/isosurface/cube_contours.h"
#include "core/mesh/build.h"

namespace polylab {

namespace {

// Central-difference gradient at a node (one-sided on the border; NaN neighbours ignored).
Vec3 node_gradient(const ScalarGrid& g, int i, int j, int k) {
  Vec3 out;
  const int at[3] = {i, j, k}, size[3] = {g.nx, g.ny, g.nz};
  for (int a = 0; a < 3; ++a) {
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    lo[a] = std::max(0, at[a] - 1);
    hi[a] = std::min(size[a] - 1, at[a] + 1);
    const double vl = g.values[g.index(lo[0], lo[1], lo[2])],
                 vh = g.values[g.index(hi[0], hi[1], hi[2])];
    out[a] = std::isnan(vl) || std::isnan(vh) || hi[a] == lo[a]
                 ? 0
                 : (vh - vl) / ((hi[a] - lo[a]) * g.cell);
  }
  return out;
}

}  // namespace

HalfedgeMesh dual_contouring(const ScalarGrid& grid, const DualContouringParams& params,
                             Progress& progress, DualContouringReport* report) {
  const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
  const float iso = float(params.iso);
  auto value = [&](int i, int j, int k) { return grid.values[grid.index(i, j, k)]; };
  auto cell_key = [&](int i, int j, int k) {
    return (uint64_t(k) * uint64_t(ny) + uint64_t(j)) * uint64_t(nx) + uint64_t(i);
  };
  // The cube edge from corner c along an axis.
  int edge_of[8][3];
  for (int c = 0; c < 8; ++c)
    for (int axis = 0; axis < 3; ++axis) {
      edge_of[c][axis] = -1;
      for (int e = 0; e < 12; ++e)
        if (kCubeEdge[e][0] == c && kCubeEdge[e][1] == (c | (1 << axis))) edge_of[c][axis] = e;
    }
  // Per cell with a crossing, the vertex of each crossed cube edge: one vertex per connected
  // piece of the cell's marching-cubes contour (Nielson 2004, "Dual marching cubes"), so two
  // sheets passing through one cell get two vertices and the result stays a manifold.
  std::unordered_map<uint64_t, std::array<uint32_t, 12>> cell_vertices;
  PolygonSoup soup;
  CrossedCells cells(grid, iso);
  for (int k = 0; k + 1 < nz; ++k) {
    progress.step(0.7 * k / (nz - 1), "placing cell vertices");
    cells.each(k, [&](int i, int j, int inside, const float* v) {
      const CubeContour& contour = cube_contour(v, inside);
      std::array<uint32_t, 12> ids;
      ids.fill(UINT32_MAX);
      int start = 0;
      for (int l = 0; l < contour.loops; ++l) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Vec3 b = Vec3::Zero(), mass = Vec3::Zero();
        const int m = contour.loop_size[l];
        for (int n = start; n < start + m; ++n) {
          const int c0 = kCubeEdge[contour.edges[n]][0], c1 = kCubeEdge[contour.edges[n]][1];
          const Vec3 p0 = grid.node(i + (c0 & 1), j + ((c0 >> 1) & 1), k + ((c0 >> 2) & 1));
          const Vec3 p1 = grid.node(i + (c1 & 1), j + ((c1 >> 1) & 1), k + ((c1 >> 2) & 1));
          const double t = double(-v[c0]) / double(v[c1] - v[c0]);
          const Vec3 p = p0 + t * (p1 - p0);
          const Vec3 normal =
              (1 - t) *
                  node_gradient(grid, i + (c0 & 1), j + ((c0 >> 1) & 1), k + ((c0 >> 2) & 1)) +
              t * node_gradient(grid, i + (c1 & 1), j + ((c1 >> 1) & 1), k + ((c1 >> 2) & 1));
          mass += p;
          if (normal.norm() > 0) {
            const Vec3 u = normal.normalized();
            A += u * u.transpose();
            b += u * u.dot(p);
          }
        }
        mass /= m;
        // Minimize |A x - b|^2 + r |x - mass|^2: the regularized QEF (the mass point wins
        // where the planes do not pin the vertex down).
        const double r = params.regularization * std::max(A.trace(), 1e-12);
        Vec3 x = (A + r * Eigen::Matrix3d::Identity()).ldlt().solve(b + r * mass);
        const Vec3 lo = grid.node(i, j, k), hi = grid.node(i + 1, j + 1, k + 1);
        if (!x.allFinite() || (x.array() < lo.array()).any() || (x.array() > hi.array()).any())
          x = mass;
        for (int n = start; n < start + m; ++n)
          ids[contour.edges[n]] = uint32_t(soup.positions.size());
        soup.positions.push_back(x);
        start += m;
      }
      cell_vertices.emplace(cell_key(i, j, k), ids);
    });
  }
  // One quad per crossed edge, from the four cells around it, counter-clockwise seen from the
  // outside (the side of larger values).
  auto emit = [&](const uint32_t q[4]) {
    const Vec3 &a = soup.positions[q[0]], &b = soup.positions[q[1]], &c = soup.positions[q[2]],
               &d = soup.positions[q[3]];
    const bool short02 = (a - c).squaredNorm() <= (b - d).squaredNorm();
    const uint32_t t[2][3] = {{q[0], q[1], short02 ? q[2] : q[3]},
                              {short02 ? q[0] : q[1], q[2], q[3]}};
    for (const auto& tri : t) {
      for (uint32_t v : tri) soup.face_vertices.push_back(v);
      soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
    }
  };
  for (int k = 0; k < nz; ++k) {
    progress.step(0.7 + 0.25 * k / nz, "joining cells");
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float v0 = value(i, j, k);
        if (std::isnan(v0)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          int e[3] = {i, j, k};
          e[axis] += 1;
          if (e[0] >= nx || e[1] >= ny || e[2] >= nz) continue;
          const float v1 = value(e[0], e[1], e[2]);
          if (std::isnan(v1) || (v0 < iso) == (v1 < iso)) continue;
          // The other two axes b, c with (axis, b, c) right-handed; cells at offsets
          // (-1,-1), (0,-1), (0,0), (-1,0) in (b, c) run counter-clockwise seen from +axis.
          const int b = (axis + 1) % 3, c = (axis + 2) % 3;
          const int offsets[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
          uint32_t q[4];
          bool complete = true;
          for (int n = 0; n < 4 && complete; ++n) {
            int cell[3] = {i, j, k};
            cell[b] += offsets[n][0];
            cell[c] += offsets[n][1];
            if (cell[b] < 0 || cell[c] < 0) {
              complete = false;
              break;
            }
            const auto it = cell_vertices.find(cell_key(cell[0], cell[1], cell[2]));
            if (it == cell_vertices.end()) {
              complete = false;
              break;
            }
            // The edge's lower end as a corner of that cell, and the cube edge from it.
            const int corner = (i - cell[0]) | (j - cell[1]) << 1 | (k - cell[2]) << 2;
            q[n] = it->second[size_t(edge_of[corner][axis])];
            complete = q[n] != UINT32_MAX;
          }
          if (!complete) continue;
          if (!(v0 < iso)) std::swap(q[1], q[3]);  // inside at the far end: face the other way
          emit(q);
        }
      }
  }
  progress.step(0.95, "building the mesh");
  BuildResult built = build_mesh(soup);
  if (report)
    report->non_manifold_repairs = built.report.non_manifold_edges +
                                   built.report.non_manifold_vertices +
                                   built.report.degenerate_faces;
  return std::move(built.mesh);
}

}  // namespace polylab
