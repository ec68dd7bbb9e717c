// Registration: absolute orientation, ICP with both metrics, trimming for partial overlap,
// coarse alignment, and the operations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/geometry/random.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/pointcloud/point_cloud.h"
#include "core/registration/icp.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

Cloud sample_bunny(size_t count, uint64_t seed) {
  SurfaceSampleParams params;
  params.count = count;
  params.seed = seed;
  const HalfedgeMesh cloud = sample_surface(make_bunny(), params);
  Cloud c{checked_points(cloud, 1, "test"), {}};
  const auto n = cloud.get_vertex_property<Vec3>("v:normal");
  for (VertexId v : cloud.vertices()) c.normals.push_back(n[v]);
  return c;
}

double size_of(const std::vector<Vec3>& points) {
  BoundingBox box;
  for (const Vec3& p : points) box.add(p);
  return box.diagonal();
}

// A random rotation of at most `degrees` and translation of at most `shift`.
RigidTransform random_motion(Random& rng, double degrees, double shift) {
  const Vec3 axis = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
  RigidTransform t;
  t.rotation =
      Eigen::AngleAxisd(rng.uniform(0.5, 1.0) * degrees * M_PI / 180, axis).toRotationMatrix();
  t.translation =
      Vec3(rng.normal(), rng.normal(), rng.normal()).normalized() * rng.uniform(0.5, 1.0) * shift;
  return t;
}

Cloud moved(const Cloud& c, const RigidTransform& t) {
  Cloud out;
  for (const Vec3& p : c.points) out.points.push_back(t.apply(p));
  for (const Vec3& n : c.normals) out.normals.push_back(t.rotation * n);
  return out;
}

// How far the recovered alignment moves the source from where the truth puts it (RMS).
double alignment_error(const std::vector<Vec3>& source, const RigidTransform& found,
                       const RigidTransform& truth) {
  double sum = 0;
  for (const Vec3& p : source) sum += (found.apply(p) - truth.apply(p)).squaredNorm();
  return std::sqrt(sum / double(source.size()));
}

}  // namespace

TEST(AbsoluteOrientation, RecoversAKnownTransformFromPairsExactly) {
  Random rng(3);
  RigidTransform truth = random_motion(rng, 170, 5);
  truth.scale = 1.7;
  const std::vector<Vec3> from = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(0.3, 0.1, 1)};
  std::vector<Vec3> to;
  for (const Vec3& p : from) to.push_back(truth.apply(p));
  const RigidTransform scaled = absolute_orientation(from, to, true);
  EXPECT_LT((scaled.rotation - truth.rotation).norm(), 1e-12);
  EXPECT_LT((scaled.translation - truth.translation).norm(), 1e-12);
  EXPECT_NEAR(scaled.scale, 1.7, 1e-12);
  // Three coplanar pairs are enough; the rigid fit of scaled data keeps the rotation.
  truth.scale = 1;
  to.clear();
  for (size_t i = 0; i < 3; ++i) to.push_back(truth.apply(from[i]));
  const RigidTransform rigid = absolute_orientation({from[0], from[1], from[2]}, to);
  EXPECT_LT((rigid.rotation - truth.rotation).norm(), 1e-12);
  EXPECT_NE(error_of([&] {
              absolute_orientation({Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)},
                                   {Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)});
            }).find("collinear"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { absolute_orientation({Vec3(0, 0, 0)}, {Vec3(0, 0, 0)}); }).find("at least 3"),
      std::string::npos);
}

TEST(Icp, RecoversARandomRigidMotionWithBothMetrics) {
  const Cloud target = sample_bunny(5000, 1);
  const double size = size_of(target.points);
  Progress progress;
  const IcpTarget tree(target.points, target.normals);
  Random rng(17);
  for (int trial = 0; trial < 3; ++trial) {
    const RigidTransform motion = random_motion(rng, 30, 0.1 * size);
    const Cloud source = moved(target, motion);
    for (IcpMetric metric : {IcpMetric::PointToPoint, IcpMetric::PointToPlane}) {
      IcpParams params;
      params.metric = metric;
      params.max_iterations = 200;
      params.stopping.tolerance = 0;
      IcpReport report;
      const RigidTransform found =
          icp(source.points, source.normals, tree, {}, params, progress, &report);
      const RigidTransform residual = found.after(motion);  // identity if recovered
      EXPECT_LT(residual.rotation_angle_degrees() * M_PI / 180, 1e-6) << int(metric);
      EXPECT_LT(residual.translation.norm(), 1e-6 * size) << int(metric);
      RecordProperty("iterations_" + std::to_string(trial) + "_" + std::to_string(int(metric)),
                     std::to_string(report.iterations));
    }
  }
}

TEST(Icp, TrimmingRecoversHalfOverlappingNoisyScansWherePlainIcpFails) {
  // Two scans of the bunny from independent samples, each seeing two thirds of it along x, so
  // half of each scan overlaps the other; the moving one with noise of 1% of the size.
  Cloud all_target = sample_bunny(20000, 1), all_source = sample_bunny(20000, 2);
  const double size = size_of(all_target.points);
  std::vector<double> xs;
  for (const Vec3& p : all_target.points) xs.push_back(p.x());
  std::sort(xs.begin(), xs.end());
  const double third = xs[xs.size() / 3], two_thirds = xs[2 * xs.size() / 3];
  Cloud target, source;
  for (size_t i = 0; i < all_target.points.size(); ++i)
    if (all_target.points[i].x() < two_thirds) {
      target.points.push_back(all_target.points[i]);
      target.normals.push_back(all_target.normals[i]);
    }
  Random rng(5);
  for (size_t i = 0; i < all_source.points.size(); ++i)
    if (all_source.points[i].x() > third) {
      source.points.push_back(all_source.points[i] +
                              0.01 * size / std::sqrt(3.0) *
                                  Vec3(rng.normal(), rng.normal(), rng.normal()));
      source.normals.push_back(all_source.normals[i]);
    }
  const RigidTransform motion = random_motion(rng, 20, 0.05 * size);
  const Cloud moving = moved(source, motion);
  const RigidTransform truth = motion.inverse();
  Progress progress;
  const IcpTarget tree(target.points, target.normals);
  IcpParams params;
  params.metric = IcpMetric::PointToPoint;
  params.max_iterations = 200;
  const RigidTransform plain = icp(moving.points, moving.normals, tree, {}, params, progress);
  params.trim_fraction = 0.5;
  const RigidTransform trimmed = icp(moving.points, moving.normals, tree, {}, params, progress);
  const double plain_error = alignment_error(moving.points, plain, truth) / size;
  const double trimmed_error = alignment_error(moving.points, trimmed, truth) / size;
  RecordProperty("plain_error_ratio", std::to_string(plain_error));
  RecordProperty("trimmed_error_ratio", std::to_string(trimmed_error));
  EXPECT_LT(trimmed_error, 0.01);
  EXPECT_GT(plain_error, 0.01) << "plain ICP is dragged by the half that has no partner";
}

TEST(Icp, PointToPlaneNeedsFewerIterations) {
  const Cloud target = sample_bunny(8000, 1), other = sample_bunny(8000, 2);
  const double size = size_of(target.points);
  Random rng(9);
  const RigidTransform motion = random_motion(rng, 15, 0.05 * size);
  const Cloud source = moved(other, motion);
  Progress progress;
  const IcpTarget tree(target.points, target.normals);
  IcpReport point, plane;
  IcpParams params;
  params.max_iterations = 300;
  params.metric = IcpMetric::PointToPoint;
  const RigidTransform a = icp(source.points, source.normals, tree, {}, params, progress, &point);
  params.metric = IcpMetric::PointToPlane;
  const RigidTransform b = icp(source.points, source.normals, tree, {}, params, progress, &plane);
  EXPECT_TRUE(point.converged());
  EXPECT_TRUE(plane.converged());
  EXPECT_LT(plane.iterations, point.iterations);
  RecordProperty("point_to_point_iterations", std::to_string(point.iterations));
  RecordProperty("point_to_plane_iterations", std::to_string(plane.iterations));
  // Both land on the truth within the sampling's resolution.
  EXPECT_LT(alignment_error(source.points, b, motion.inverse()) / size, 2e-3);
  EXPECT_LT(alignment_error(source.points, a, motion.inverse()) / size, 5e-3);
  EXPECT_GT(plane.rms.front(), plane.rms.back());
}

TEST(Icp, CoarseAlignmentFindsALargeRotation) {
  const Cloud target = sample_bunny(4000, 1);
  const double size = size_of(target.points);
  RigidTransform motion;
  motion.rotation = Eigen::AngleAxisd(2.2, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  motion.translation = Vec3(0.5, -0.2, 0.3) * size;
  const Cloud source = moved(target, motion);
  Progress progress;
  const IcpTarget tree(target.points, target.normals);
  IcpParams params;
  params.metric = IcpMetric::PointToPoint;
  const RigidTransform direct = icp(source.points, source.normals, tree, {}, params, progress);
  const RigidTransform coarse =
      coarse_alignment(source.points, source.normals, tree, params, progress);
  const RigidTransform refined = icp(source.points, source.normals, tree, coarse, params, progress);
  EXPECT_GT(alignment_error(source.points, direct, motion.inverse()) / size, 0.05)
      << "ICP alone is stuck";
  EXPECT_LT(alignment_error(source.points, refined, motion.inverse()) / size, 1e-4);
}

// Two simulated range scans of the bunny (noise, dropout, normals estimated) from viewpoints
// about 50 degrees apart, one moved: register.icp with its defaults must put it back. Without
// a fraction or a distance to drop pairs by, the parts only one scan sees once dragged the
// result from 2% of the diagonal off to 4%; the median rule drops them.
TEST(RegistrationOperations, TheDefaultsAlignTwoPartiallyOverlappingScans) {
  auto scan = [](const char* z, const char* seed) {
    Model m{make_sample("bunny"), {}};
    run_op(m, "points.scan", {{"viewpoint_x", "20"}, {"viewpoint_z", z}, {"seed", seed}});
    run_op(m, "points.normals", {});
    return m;
  };
  const Model target = scan("10", "1"), truth = scan("-10", "2");
  Model moving = truth;
  run_op(moving, "mesh.transform",
         {{"matrix", "0.9950042 -0.0998334 0 0.3 0.0998334 0.9950042 0 -0.2 0 0 1 0.1"}});
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return target; };
  auto error = [&](const Model& m) {
    double sum = 0;
    for (VertexId v : m.mesh.vertices())
      sum += (m.mesh.position(v) - truth.mesh.position(v)).norm();
    return sum / double(m.mesh.n_vertices()) / bounding_box(truth.mesh).diagonal();
  };
  const double before = error(moving);
  Progress progress;
  const Operation& op = registry().get("register.icp");
  const OpResult r =
      run_operation(moving, op, op.parse(nlohmann::json{{"target", "t"}}), progress, &resolver);
  RecordProperty("error_before", std::to_string(before));
  RecordProperty("error_after", std::to_string(error(moving)));
  EXPECT_GT(before, 0.015);
  EXPECT_LT(error(moving), 0.002);
  EXPECT_EQ(r.figures["stopped"], "converged");
}

TEST(RegistrationOperations, AlignToATargetAndRefuseWhatCannotBeAligned) {
  Model target{make_sample("points-bunny"), {}};
  Model scan = target;
  Random rng(4);
  transform_mesh(scan.mesh, random_motion(rng, 20, 0.5));
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return target; };
  Progress progress;
  const Operation& op = registry().get("register.icp");
  const OpResult r = run_operation(
      scan, op, op.parse(nlohmann::json{{"target", "sample:points-bunny"}}), progress, &resolver);
  EXPECT_LT(r.figures["rms_ratio"].get<double>(), 1e-6);
  EXPECT_GT(r.figures["rms_per_iteration"].size(), 2u);
  // One RMS at the start and one after each iteration, through a coarse stage too.
  EXPECT_EQ(r.figures["rms_per_iteration"].size(), r.figures["iterations"].get<size_t>() + 1);
  {
    Model coarse = target;
    transform_mesh(coarse.mesh, random_motion(rng, 20, 0.5));
    const OpResult c = run_operation(
        coarse, op, op.parse(nlohmann::json{{"target", "sample:points-bunny"}, {"init", "coarse"}}),
        progress, &resolver);
    EXPECT_EQ(c.figures["rms_per_iteration"].size(), c.figures["iterations"].get<size_t>() + 1);
  }
  EXPECT_EQ(r.figures["transform"].size(), 16u);
  EXPECT_TRUE(scan.mesh.has_vertex_property("v:residual"));
  for (VertexId v : scan.mesh.vertices())
    ASSERT_LT((scan.mesh.position(v) - target.mesh.position(v)).norm(), 1e-5);

  // Far apart with a small rejection distance: no overlap, and the model stays put.
  Model far = target;
  RigidTransform away;
  away.translation = Vec3(100, 0, 0);
  transform_mesh(far.mesh, away);
  const Vec3 before = far.mesh.position(VertexId(0));
  EXPECT_NE(error_of([&] {
              run_operation(
                  far, op,
                  op.parse(nlohmann::json{{"target", "x"}, {"reject_distance_ratio", 0.05}}),
                  progress, &resolver);
            }).find("do not overlap"),
            std::string::npos);
  EXPECT_EQ(far.mesh.position(VertexId(0)), before);

  // Clicked pairs: a known motion, recovered exactly.
  const Operation& pairs = registry().get("register.pairs");
  Model box{make_cube(2.0, 2), {}};
  const OpResult p = run_operation(
      box, pairs,
      pairs.parse(
          nlohmann::json{{"pairs", "0 0 0 > 1 2 3; 1 0 0 > 1 3 3; 0 1 0 > 0 2 3; 0 0 1 > 1 2 4"}}),
      progress);
  EXPECT_NEAR(p.figures["rotation_degrees"].get<double>(), 90, 1e-9);
  EXPECT_LT(p.figures["max_pair_error"].get<double>(), 1e-12);
  EXPECT_NE(
      error_of([&] {
        run_operation(box, pairs, pairs.parse(nlohmann::json{{"pairs", "1 2 > 3 4 5"}}), progress);
      }).find("three numbers"),
      std::string::npos);

  // Merging: a scan displaced from the reference is aligned onto it first, then merged.
  const Operation& merge = registry().get("points.merge");
  Model reference = target;
  const ModelResolver scans = [&](const std::string&) -> const Model& { return scan; };
  transform_mesh(scan.mesh, random_motion(rng, 15, 0.3));
  const OpResult m = run_operation(reference, merge,
                                   merge.parse(nlohmann::json{{"other", "scan"}, {"align", "icp"}}),
                                   progress, &scans);
  EXPECT_EQ(m.figures["points"], 40000);
  EXPECT_LT(m.figures["rms_ratio"].get<double>(), 1e-6);
  for (uint32_t i = 0; i < 20000; i += 997)  // the merged copy lies on the original
    EXPECT_LT(
        (reference.mesh.position(VertexId(20000 + i)) - target.mesh.position(VertexId(i))).norm(),
        1e-5);
}
