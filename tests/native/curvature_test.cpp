// Curvature against closed forms: spheres, cylinders, tori, and the Gauss-Bonnet theorem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/curvature/gaussian_curvature.h"
#include "core/curvature/mean_curvature.h"
#include "core/curvature/principal_curvature.h"
#include "core/mesh/build.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Relative errors |value / expected - 1| at interior vertices.
std::vector<double> relative_errors(const HalfedgeMesh& m, const std::vector<double>& values,
                                    double expected) {
  std::vector<double> out;
  for (VertexId v : m.vertices())
    if (!m.is_boundary(v)) out.push_back(std::abs(values[v.idx()] / expected - 1));
  return out;
}

}  // namespace

TEST(Curvature, SphereMeanAndGaussianWithinOnePercent) {
  const double r = 2.5;
  HalfedgeMesh sphere = make_icosphere(r, 5);  // 10,242 vertices
  ASSERT_EQ(sphere.n_vertices(), 10242u);
  const std::vector<double> h = mean_curvature(sphere, quiet);
  const GaussianCurvature k = gaussian_curvature(sphere, quiet);
  const std::vector<double> eh = relative_errors(sphere, h, 1 / r),
                            ek = relative_errors(sphere, k.values, 1 / (r * r));
  EXPECT_LT(median(eh), 0.01);
  EXPECT_LT(median(ek), 0.01);
  // Beyond the aim: on this near-regular mesh every vertex is within 0.1% and 2%.
  EXPECT_LT(*std::max_element(eh.begin(), eh.end()), 1e-3);
  EXPECT_LT(*std::max_element(ek.begin(), ek.end()), 0.02);
  const PrincipalCurvatures p = principal_curvatures(sphere, {2}, quiet);
  EXPECT_LT(median(relative_errors(sphere, p.k_max, 1 / r)), 0.01);
  EXPECT_LT(median(relative_errors(sphere, p.k_min, 1 / r)), 0.01);
}

TEST(Curvature, CylinderHasZeroGaussianAndPrincipalCurvaturesZeroAndOneOverR) {
  const double r = 0.8;
  HalfedgeMesh cylinder = make_cylinder(r, 2.0, 96, 48);
  const GaussianCurvature k = gaussian_curvature(cylinder, quiet);
  const PrincipalCurvatures p = principal_curvatures(cylinder, {2}, quiet);
  const std::vector<double> h = mean_curvature(cylinder, quiet);
  std::vector<double> gauss, kmax, kmin, mean, axis_along_min, boundary_mean;
  for (VertexId v : cylinder.vertices()) {
    const size_t i = v.idx();
    if (cylinder.is_boundary(v)) {
      boundary_mean.push_back(std::abs(h[i] * r * 2 - 1));
      continue;
    }
    gauss.push_back(std::abs(k.values[i]) * r * r);
    kmax.push_back(std::abs(p.k_max[i] * r - 1));
    kmin.push_back(std::abs(p.k_min[i]) * r);
    mean.push_back(std::abs(h[i] * 2 * r - 1));
    axis_along_min.push_back(1 - std::abs(p.direction_min[i].z()));  // k_min runs along the axis
  }
  EXPECT_LT(median(gauss), 1e-3) << "Gaussian curvature of a developable surface is ~0";
  EXPECT_LT(median(kmax), 0.01);
  EXPECT_LT(median(kmin), 0.01);
  EXPECT_LT(median(mean), 0.01);
  EXPECT_LT(median(axis_along_min), 1e-3);
  // Boundary vertices are handled (by the quadric fit), not left out.
  EXPECT_LT(median(boundary_mean), 0.05);
}

TEST(Curvature, GaussBonnetHoldsToRoundingOnClosedAndOpenMeshes) {
  struct Case {
    const char* name;
    HalfedgeMesh mesh;
  };
  std::vector<Case> cases;
  cases.push_back({"sphere", make_icosphere(1.0, 4)});
  cases.push_back({"torus", make_torus(1.0, 0.35, 64, 32)});
  cases.push_back({"bunny", make_bunny()});
  cases.push_back({"noisy cube", make_sample("noisy-cube")});
  cases.push_back({"grid (a disc)", make_grid(12, 9)});
  cases.push_back({"cylinder (an annulus)", make_cylinder(1.0, 1.0, 24, 6)});
  for (const Case& c : cases) {
    const double chi = double(euler_characteristic(c.mesh));
    EXPECT_NEAR(gaussian_curvature(c.mesh, quiet).total_angle_defect, 2 * M_PI * chi, 1e-9)
        << c.name;
  }
}

TEST(Curvature, TorusGaussianCurvatureIsPositiveOutsideAndNegativeInside) {
  const double major = 1.0;
  HalfedgeMesh torus = make_torus(major, 0.4, 96, 48);
  const GaussianCurvature k = gaussian_curvature(torus, quiet);
  size_t checked = 0;
  for (VertexId v : torus.vertices()) {
    const Vec3& p = torus.position(v);
    const double rho = std::hypot(p.x(), p.y());
    // Away from the two circles where K changes sign (the top and bottom of the tube).
    if (std::abs(rho - major) < 0.05) continue;
    EXPECT_EQ(k.values[v.idx()] > 0, rho > major) << "at rho = " << rho;
    ++checked;
  }
  EXPECT_GT(checked, 4000u);
}

TEST(Curvature, PolygonMeshesAndDegenerateInputGiveFieldsNotCrashes) {
  // A quad torus through the operation (it triangulates a copy), and a mesh with a zero-area
  // triangle and an isolated vertex: curvature is finite where defined and NaN only there.
  Model quads{make_torus(1.0, 0.4, 48, 24, true), {}};
  Progress progress;
  const Operation& mean = registry().get("curvature.mean");
  const OpResult r = run_operation(quads, mean, mean.parse(nlohmann::json::object()), progress);
  EXPECT_NEAR(r.figures["mean_curvature"]["max"].get<double>(), 0.5 * (1 / 0.4 + 1 / 1.4), 0.05);
  EXPECT_TRUE(quads.mesh.is_quad_mesh()) << "the model keeps its quads";

  PolygonSoup soup = to_soup(make_grid(4, 4));
  soup.positions.push_back(
      {0.125, 0, 0});  // a sliver on the boundary: collinear with vertices 0 and 1
  const uint32_t n = uint32_t(soup.positions.size() - 1);
  soup.positions.push_back({7, 7, 7});  // isolated
  soup.face_vertices.insert(soup.face_vertices.end(), {1, 0, n});
  soup.face_offsets.push_back(uint32_t(soup.face_vertices.size()));
  BuildResult b = build_mesh(soup);
  Model odd{std::move(b.mesh), b.report};
  for (const char* op : {"curvature.mean", "curvature.gaussian", "curvature.principal"}) {
    const Operation& o = registry().get(op);
    EXPECT_NO_THROW(run_operation(odd, o, o.parse(nlohmann::json::object()), progress)) << op;
  }
  auto h = odd.mesh.get_vertex_property<double>("v:mean_curvature");
  EXPECT_TRUE(std::isnan(h[VertexId(n + 1)])) << "an isolated vertex has no curvature";
  for (VertexId v : odd.mesh.vertices()) {
    EXPECT_FALSE(std::isinf(h[v]));
  }
}
