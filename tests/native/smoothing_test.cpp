// Smoothing and denoising, with measured figures: noise removed, volume kept, features kept,
// boundaries and selections respected, stability at large steps.
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/measures.h"
#include "core/mesh/topology.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "core/smoothing/bilateral_denoising.h"
#include "core/smoothing/implicit_smoothing.h"
#include "core/smoothing/laplacian_smoothing.h"
#include "core/smoothing/normal_filtering.h"
#include "test_util.h"

using namespace polylab;

namespace {

// A unit sphere (10,242 vertices) with Gaussian radial noise of 1% of the radius.
HalfedgeMesh noisy_sphere() {
  HalfedgeMesh m = make_icosphere(1.0, 5);
  Random rng(17);
  for (Vec3& p : m.positions()) p *= 1 + 0.01 * rng.normal();
  return m;
}

// RMS distance of the vertices from the true sphere, radius 1.
double rms_radial_error(const HalfedgeMesh& m) {
  double sq = 0;
  for (VertexId v : m.vertices()) sq += std::pow(m.position(v).norm() - 1.0, 2);
  return std::sqrt(sq / double(m.n_vertices()));
}

// The cube's feature edges: edges whose faces had normals 90 degrees apart on the clean cube.
// Returns the worst deviation from 90 degrees of their dihedral angles, in degrees.
double worst_feature_angle_error(const HalfedgeMesh& clean, const HalfedgeMesh& smoothed) {
  double worst = 0;
  for (EdgeId e : clean.edges()) {
    if (clean.is_boundary(e)) continue;
    const double c = face_normal(clean, clean.face(e, 0)).dot(face_normal(clean, clean.face(e, 1)));
    if (std::abs(c) > 0.5) continue;  // not a feature edge
    const Vec3 a = face_normal(smoothed, smoothed.face(e, 0)),
               b = face_normal(smoothed, smoothed.face(e, 1));
    const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI;
    worst = std::max(worst, std::abs(angle - 90));
  }
  return worst;
}

HalfedgeMesh noisy_cube(const HalfedgeMesh& clean) {
  HalfedgeMesh m = clean;
  add_noise(m, {0.15 * edge_length_stats(clean).mean, true, 5});
  return m;
}

// Mean deviation from 90 degrees over the feature edges.
double mean_feature_angle_error(const HalfedgeMesh& clean, const HalfedgeMesh& smoothed) {
  double sum = 0;
  size_t n = 0;
  for (EdgeId e : clean.edges()) {
    if (clean.is_boundary(e)) continue;
    if (std::abs(face_normal(clean, clean.face(e, 0)).dot(face_normal(clean, clean.face(e, 1)))) >
        0.5)
      continue;
    const Vec3 a = face_normal(smoothed, smoothed.face(e, 0)),
               b = face_normal(smoothed, smoothed.face(e, 1));
    sum += std::abs(std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI - 90);
    ++n;
  }
  return sum / double(n);
}

}  // namespace

TEST(Smoothing, TaubinKeepsVolumeAndBothRemoveNoise) {
  // The noise is white per vertex, so its low-frequency part looks like shape to any local
  // filter: a 5x cut needs a narrow pass band (k_PB = 1/lambda + 1/mu = 0.02) and many steps.
  const HalfedgeMesh noisy = noisy_sphere();
  const double noise = rms_radial_error(noisy), volume = enclosed_volume(noisy);
  HalfedgeMesh taubin = noisy;
  smooth_taubin(taubin, {300, 0.5, -0.505, LaplacianWeights::Uniform, {}}, quiet);
  const double taubin_gain = noise / rms_radial_error(taubin);
  EXPECT_GT(taubin_gain, 5.0);
  EXPECT_LT(std::abs(enclosed_volume(taubin) / volume - 1), 0.01);

  // (The implicit flow's volume is its rescaling's doing:
  // ImplicitVolumeRescalingUndoesTheFlowsShrinking.)
  HalfedgeMesh implicit = noisy;
  smooth_implicit(implicit, {1.0, 3, true, {}}, quiet);
  const double implicit_gain = noise / rms_radial_error(implicit);
  EXPECT_GT(implicit_gain, 5.0);
  RecordProperty("taubin_rms_gain", std::to_string(taubin_gain));
  RecordProperty("implicit_rms_gain", std::to_string(implicit_gain));
}

TEST(Smoothing, ImplicitVolumeRescalingUndoesTheFlowsShrinking) {
  // Mean-curvature flow shrinks a closed surface; preserve_volume scales the step's result
  // about its centroid by the cube root of the volume lost (Desbrun et al. 1999, sec. 2.3).
  // Off the origin, so that a scaling about the wrong point shows.
  HalfedgeMesh noisy = noisy_sphere();
  for (VertexId v : noisy.vertices()) noisy.position(v) += Vec3(3, -1, 2);
  const double before = enclosed_volume(noisy);
  HalfedgeMesh flowed = noisy, kept = noisy;
  smooth_implicit(flowed, {2.0, 1, false, {}}, quiet);
  smooth_implicit(kept, {2.0, 1, true, {}}, quiet);
  const double after = enclosed_volume(flowed);
  EXPECT_LT(after, 0.995 * before) << "the flow itself shrinks the sphere";
  Vec3 centroid = Vec3::Zero();
  for (VertexId v : flowed.vertices()) centroid += flowed.position(v);
  centroid /= double(flowed.n_vertices());
  const double scale = std::cbrt(before / after);
  for (VertexId v : flowed.vertices())
    ASSERT_LT((kept.position(v) - (centroid + scale * (flowed.position(v) - centroid))).norm(),
              1e-12);
  EXPECT_NEAR(enclosed_volume(kept) / before, 1.0, 1e-9);
}

TEST(Smoothing, UniformLaplacianShrinksAndTaubinDoesNot) {
  HalfedgeMesh m = make_icosphere(1.0, 4);
  double volume = enclosed_volume(m);
  const double start = volume;
  for (int i = 0; i < 5; ++i) {
    smooth_laplacian(m, {10, 0.5, LaplacianWeights::Uniform, {}}, quiet);
    const double v = enclosed_volume(m);
    EXPECT_LT(v, volume) << "every round of Laplacian smoothing loses volume";
    volume = v;
  }
  EXPECT_LT(volume, 0.9 * start) << "50 steps shrink a sphere by over 10% in volume";
  HalfedgeMesh t = make_icosphere(1.0, 4);
  smooth_taubin(t, {20, 0.5, -0.53, LaplacianWeights::Uniform, {}}, quiet);
  EXPECT_NEAR(enclosed_volume(t) / start, 1.0, 0.01) << "Taubin neither shrinks nor inflates much";
}

TEST(Smoothing, ImplicitFlowIsStableFarBeyondTheExplicitLimit) {
  // Explicit Euler on M^-1 L is stable to dt ~ 0.5 h^2; take 100 and 10,000 times that.
  for (double step : {50.0, 5000.0}) {
    for (bool preserve : {false, true}) {
      HalfedgeMesh m = noisy_sphere();
      smooth_implicit(m, {step, 3, preserve, {}}, quiet);
      EXPECT_MESH_VALID(m);
      for (VertexId v : m.vertices()) {
        ASSERT_TRUE(m.position(v).allFinite()) << step;
      }
      if (preserve) {
        // Mean-curvature flow keeps a sphere round; rescaled, it is the unit sphere again
        // (within 1% of the radius even at the largest step, where the linearization is rough).
        EXPECT_LT(rms_radial_error(m), 0.01) << step;
      }
    }
  }
}

TEST(Smoothing, FeaturePreservingMethodsKeepCubeEdgesWhileLaplacianRoundsThem) {
  const HalfedgeMesh clean = make_cube(2.0, 16);
  const HalfedgeMesh noisy = noisy_cube(clean);
  HalfedgeMesh filtered = noisy, bilateral = noisy, laplacian = noisy;
  denoise_normal_filtering(filtered, {20, 0.35, 20, {}}, quiet);
  const double h = edge_length_stats(clean).mean;
  denoise_bilateral(bilateral, {3, h, 0.1 * h, {}}, quiet);
  smooth_laplacian(laplacian, {20, 0.5, LaplacianWeights::Uniform, {}}, quiet);
  const double e_filter = worst_feature_angle_error(clean, filtered);
  const double e_laplacian = worst_feature_angle_error(clean, laplacian);
  EXPECT_LT(e_filter, 10.0) << "every cube edge keeps its right angle";
  EXPECT_GT(mean_feature_angle_error(clean, laplacian), 30.0) << "plain smoothing rounds the edges";
  // Fleishman's filter moves vertices on an edge along their (diagonal) normal, so it rounds
  // edges somewhat; it still keeps them far better than Laplacian smoothing.
  const double b_mean = mean_feature_angle_error(clean, bilateral),
               l_mean = mean_feature_angle_error(clean, laplacian);
  EXPECT_LT(b_mean, 0.25 * l_mean);
  RecordProperty("normal_filter_worst_degrees", std::to_string(e_filter));
  RecordProperty("bilateral_mean_degrees", std::to_string(b_mean));
  RecordProperty("bilateral_worst_degrees",
                 std::to_string(worst_feature_angle_error(clean, bilateral)));
  RecordProperty("laplacian_worst_degrees", std::to_string(e_laplacian));
  // And the noise is actually gone from the faces: normals close to the clean ones.
  double sum = 0;
  for (FaceId f : clean.faces())
    sum += std::acos(std::clamp(face_normal(clean, f).dot(face_normal(filtered, f)), -1.0, 1.0));
  EXPECT_LT(sum / double(clean.n_faces()) * 180 / M_PI, 3.0);
}

TEST(Smoothing, FixedBoundaryStaysBitIdenticalAndSelectionsLimitTheChange) {
  HalfedgeMesh grid = make_grid(30, 30);
  add_noise(grid, {0.01, false, 3});
  Model model{grid, {}};
  const Operation* ops[] = {&registry().get("smooth.laplacian"), &registry().get("smooth.taubin"),
                            &registry().get("smooth.implicit"), &registry().get("smooth.bilateral"),
                            &registry().get("smooth.normal_filter")};
  Progress progress;
  for (const Operation* op : ops) {
    Model m = model;
    run_operation(m, *op, op->parse(nlohmann::json{{"fix_boundary", true}}), progress);
    size_t moved = 0;
    for (VertexId v : m.mesh.vertices()) {
      if (grid.is_boundary(v)) {
        EXPECT_EQ(m.mesh.position(v), grid.position(v)) << op->name;
      } else {
        moved += m.mesh.position(v) != grid.position(v);
      }
    }
    EXPECT_GT(moved, 700u) << op->name << " moves the interior";
  }
  // A selection by field: only vertices with x < 0.5 may move.
  auto left = model.mesh.add_vertex_property<double>("v:left");
  for (VertexId v : model.mesh.vertices()) left[v] = model.mesh.position(v).x() < 0.5 ? 1 : 0;
  for (const Operation* op : ops) {
    Model m = model;
    run_operation(m, *op, op->parse(nlohmann::json{{"selection", "left"}}), progress);
    for (VertexId v : m.mesh.vertices()) {
      if (grid.position(v).x() >= 0.5) {
        EXPECT_EQ(m.mesh.position(v), grid.position(v)) << op->name;
      }
    }
  }
  Model m = model;
  const Operation& taubin = registry().get("smooth.taubin");
  EXPECT_THROW(
      run_operation(m, taubin, taubin.parse(nlohmann::json{{"selection", "nope"}}), progress),
      InputError);
  EXPECT_THROW(run_operation(m, taubin, taubin.parse(nlohmann::json{{"lambda", 0.6}, {"mu", -0.5}}),
                             progress),
               InputError)
      << "mu must be below -lambda";
}

TEST(Smoothing, DegenerateInputNeverGivesNaN) {
  // Zero-area triangles, duplicated vertices and an isolated vertex, through every filter.
  PolygonSoup soup = to_soup(make_sample("noisy-sphere"));
  soup.positions.push_back(soup.positions[0]);  // a copy of vertex 0 ...
  const uint32_t copy = uint32_t(soup.positions.size() - 1);
  soup.positions.push_back({5, 5, 5});  // ... and an isolated vertex
  // A zero-area fin on a separate little triangle: three collinear points.
  const uint32_t a = uint32_t(soup.positions.size());
  soup.positions.push_back({3, 0, 0});
  soup.positions.push_back({4, 0, 0});
  soup.positions.push_back({3.5, 0, 0});
  soup.add_face({a, a + 1, a + 2});
  soup.add_face({copy, a, a + 2});
  BuildResult b = build_mesh(soup);
  Progress progress;
  for (const char* name : {"smooth.laplacian", "smooth.taubin", "smooth.implicit",
                           "smooth.bilateral", "smooth.normal_filter"}) {
    Model m{b.mesh, b.report};
    const Operation& op = registry().get(name);
    for (const auto& weights : {std::string("uniform"), std::string("cotangent")}) {
      nlohmann::json params = nlohmann::json::object();
      if (name == std::string("smooth.laplacian")) params["weights"] = weights;
      try {
        run_operation(m, op, op.parse(params), progress);
      } catch (const Error& e) {
        ADD_FAILURE() << name << ": " << e.what();
      }
      for (VertexId v : m.mesh.vertices()) ASSERT_TRUE(m.mesh.position(v).allFinite()) << name;
    }
  }
}

TEST(Smoothing, ImplicitConjugateGradientsAgreeWithCholesky) {
  // Large meshes are solved by CG; on a small one both solvers must give the same surface.
  const HalfedgeMesh noisy = noisy_sphere();
  HalfedgeMesh direct = noisy, iterative = noisy;
  const ImplicitSmoothingReport a = smooth_implicit(direct, {5.0, 2, true, {}, 1 << 30}, quiet);
  const ImplicitSmoothingReport b = smooth_implicit(iterative, {5.0, 2, true, {}, 0}, quiet);
  EXPECT_TRUE(a.used_cholesky);
  EXPECT_FALSE(b.used_cholesky);
  EXPECT_GT(b.cg_iterations, 0);
  double worst = 0;
  for (VertexId v : noisy.vertices())
    worst = std::max(worst, (direct.position(v) - iterative.position(v)).norm());
  EXPECT_LT(worst, 1e-7);
}
