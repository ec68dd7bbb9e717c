#include "core/reconstruction/level_set.h"

#include <cmath>

#include "core/isosurface/marching_cubes.h"
#include "core/mesh/measures.h"
#include "core/pointcloud/point_cloud.h"
#include "core/reconstruction/point_distance.h"
#include "core/spatial/point_kdtree.h"

namespace polylab {

namespace {

// Sets phi to the signed distance to its own zero level set (the crossings on grid edges,
// linearly interpolated) at every node nearer than `band`; farther nodes get +-band.
void reinitialize(ScalarGrid& phi, float band) {
  std::vector<Vec3> crossings;
  const int nx = phi.nx, ny = phi.ny, nz = phi.nz;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float a = phi.values[phi.index(i, j, k)];
        const int step[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (const auto& s : step) {
          const int i1 = i + s[0], j1 = j + s[1], k1 = k + s[2];
          if (i1 >= nx || j1 >= ny || k1 >= nz) continue;
          const float b = phi.values[phi.index(i1, j1, k1)];
          if ((a < 0) == (b < 0)) continue;
          const double t = double(a) / double(a - b);
          crossings.push_back(phi.node(i, j, k) + t * phi.cell * Vec3(s[0], s[1], s[2]));
        }
      }
  if (crossings.empty()) return;
  const PointKdTree tree(std::move(crossings));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        float& v = phi.values[phi.index(i, j, k)];
        if (std::abs(v) >= band) {
          v = v < 0 ? -band : band;
          continue;
        }
        double d2;
        tree.nearest(phi.node(i, j, k), &d2);
        v = float(std::min(std::sqrt(d2), double(band))) * (v < 0 ? -1.0f : 1.0f);
      }
}

}  // namespace

HalfedgeMesh reconstruct_level_set(const std::vector<Vec3>& points,
                                   const std::vector<Vec3>& normals, const LevelSetParams& params,
                                   Progress& progress, LevelSetReport* report) {
  if (points.size() < 10) throw InputError("level-set reconstruction needs at least 10 points");
  // The initial surface is the data's signed distance closed by a Poisson surface of the same
  // points, so an open or holed band never lets inside and outside meet, and holes start from
  // a smooth patch; the data term acts where the band knows the distance.
  ProgressStages stage(progress);
  stage(0.0, 0.3);
  const HalfedgeMesh closing = closing_surface(points, normals, params.resolution, progress);
  ScalarGrid phi = closing_grid(points, closing, params.resolution, 4);
  const double h = phi.cell;
  // The band must bridge the gaps between samples, or inside and outside meet.
  const float band = float(distance_band(mean_point_spacing(points), h));
  stage(0.3, 0.4);
  signed_distance_from_points(points, normals, phi, {6, band, 0}, progress);
  const std::vector<float> data = phi.values;
  stage(0.4, 0.5);
  std::vector<float> data_share;
  close_with_surface(phi, closing, points, band, progress, &data_share);
  LevelSetReport r;
  r.cell = h;
  for (float v : phi.values) r.enclosed_nodes += v < 0;

  // The data: the signed distance to the points' tangent planes where the band knows it.
  const int nx = phi.nx, ny = phi.ny, nz = phi.nz;
  const size_t sy = size_t(nx), sz = size_t(nx) * size_t(ny);
  const double lambda = params.smoothness * h;
  const double weight = params.data_weight / h;  // time is measured in lengths, as for kappa
  // Updates reach 3 cells from the surface; distances are kept one cell beyond (within the
  // band: the closed field's far nodes hold +-band, and only their sign matters).
  const float active_band = float(std::min(double(band), 3 * h));
  const float kept_band = std::min(band, active_band + float(h));
  reinitialize(phi, kept_band);
  std::vector<float> next = phi.values;
  // The narrow band of updated nodes; the surface moves less than a cell between
  // reinitializations, so the band is found again only after each.
  std::vector<size_t> active;
  auto find_band = [&] {
    active.clear();
    for (int k = 1; k + 1 < nz; ++k)
      for (int j = 1; j + 1 < ny; ++j)
        for (int i = 1; i + 1 < nx; ++i) {
          const size_t n = phi.index(i, j, k);
          if (std::abs(phi.values[n]) < active_band) active.push_back(n);
        }
    r.band_nodes = active.size();
  };
  find_band();
  // Stable explicit steps: h^2/6 over the diffusion coefficient, 1/2 over the data weight.
  const double dt = std::min(0.5 / std::max(weight, 1e-30), h * h / (6 * std::max(lambda, 1e-30)));
  if (params.on_step) params.on_step(0, phi);
  for (int it = 0; it < params.iterations; ++it) {
    stage(0.5 + 0.45 * it / params.iterations, 0.5 + 0.45 * (it + 1) / params.iterations);
    progress.step(0, "level-set evolution");
    const float* f = phi.values.data();
    const double inv2h = 1 / (2 * h), invh2 = 1 / (h * h);
    for (size_t n : active) {
      const double c = f[n];
      const double xm = f[n - 1], xp = f[n + 1], ym = f[n - sy], yp = f[n + sy], zm = f[n - sz],
                   zp = f[n + sz];
      const double px = (xp - xm) * inv2h, py = (yp - ym) * inv2h, pz = (zp - zm) * inv2h;
      const double g2 = px * px + py * py + pz * pz;
      // Mean curvature times |grad phi|, central differences.
      double curvature = 0;
      if (g2 > 1e-12) {
        const double pxx = (xp - 2 * c + xm) * invh2, pyy = (yp - 2 * c + ym) * invh2,
                     pzz = (zp - 2 * c + zm) * invh2;
        const double pxy =
            (f[n + 1 + sy] - f[n + 1 - sy] - f[n - 1 + sy] + f[n - 1 - sy]) * 0.25 * invh2;
        const double pxz =
            (f[n + 1 + sz] - f[n + 1 - sz] - f[n - 1 + sz] + f[n - 1 - sz]) * 0.25 * invh2;
        const double pyz =
            (f[n + sy + sz] - f[n + sy - sz] - f[n - sy + sz] + f[n - sy - sz]) * 0.25 * invh2;
        curvature =
            (pxx * (py * py + pz * pz) + pyy * (px * px + pz * pz) + pzz * (px * px + py * py) -
             2 * (px * py * pxy + px * pz * pxz + py * pz * pyz)) /
            g2;
      }
      // The data pulls where the points are near, fading out where the closing decides.
      const double fidelity = data_share[n] > 0 ? data_share[n] * weight * (data[n] - c) : 0.0;
      next[n] = float(c + dt * (fidelity + lambda * curvature));
    }
    for (size_t n : active) phi.values[n] = next[n];
    if ((it + 1) % std::max(1, params.reinitialize_every) == 0 || it + 1 == params.iterations) {
      reinitialize(phi, kept_band);
      next = phi.values;
      find_band();
    }
    if (params.on_step) params.on_step(it + 1, phi);
  }
  stage(0.95, 1.0);
  HalfedgeMesh mesh = marching_cubes(phi, MarchingCubesParams{}, progress);
  if (report) *report = r;
  return mesh;
}

}  // namespace polylab
