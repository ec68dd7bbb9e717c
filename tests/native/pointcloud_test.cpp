// Point clouds: neighbour search, normals, downsampling, outliers and subsampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/random.h"
#include "core/mesh/measures.h"
#include "core/ops/registry.h"
#include "core/pointcloud/downsample.h"
#include "core/pointcloud/normals.h"
#include "core/pointcloud/outliers.h"
#include "core/pointcloud/point_cloud.h"
#include "core/pointcloud/subsample.h"
#include "core/samples/samples.h"
#include "core/spatial/point_kdtree.h"
#include "test_util.h"

using namespace polylab;

namespace {

HalfedgeMesh cloud_of(const std::vector<Vec3>& points) {
  HalfedgeMesh cloud;
  for (const Vec3& p : points) cloud.new_vertex(p);
  return cloud;
}

std::vector<Vec3> random_points(size_t n, uint64_t seed) {
  Random rng(seed);
  std::vector<Vec3> points(n);
  for (Vec3& p : points) p = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
  return points;
}

// The outward normal of the torus R = 1, r = 0.4 around z at p.
Vec3 torus_normal(const Vec3& p) {
  const Vec3 ring = Vec3(p.x(), p.y(), 0).normalized();
  return (p - ring).normalized();
}

// Mean angle (degrees) between estimated and true normals, and how many point inward.
std::pair<double, size_t> compare_normals(const HalfedgeMesh& cloud,
                                          const std::vector<Vec3>& normals,
                                          const std::function<Vec3(const Vec3&)>& truth) {
  double sum = 0;
  size_t inward = 0;
  for (VertexId v : cloud.vertices()) {
    const double c = normals[v.idx()].dot(truth(cloud.position(v)));
    sum += std::acos(std::min(1.0, std::abs(c))) * 180 / M_PI;
    inward += c < 0;
  }
  return {sum / double(cloud.n_vertices()), inward};
}

}  // namespace

TEST(PointKdTree, AgreesWithBruteForce) {
  const std::vector<Vec3> points = random_points(2000, 3);
  const PointKdTree tree(points);
  for (const Vec3& q : random_points(50, 9)) {
    std::vector<std::pair<double, uint32_t>> all;
    for (uint32_t i = 0; i < points.size(); ++i) all.push_back({(points[i] - q).squaredNorm(), i});
    std::sort(all.begin(), all.end());
    const std::vector<uint32_t> knn = tree.knn(q, 8);
    ASSERT_EQ(knn.size(), 8u);
    for (size_t i = 0; i < 8; ++i) EXPECT_EQ(knn[i], all[i].second);
    std::vector<uint32_t> within;
    tree.radius(q, 0.1, within);
    const size_t expected = size_t(
        std::count_if(all.begin(), all.end(), [](const auto& a) { return a.first <= 0.01; }));
    EXPECT_EQ(within.size(), expected);
  }
  const std::vector<uint32_t> self = self_knn(tree, 4);
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = 0; j < 4; ++j) EXPECT_NE(self[4 * i + j], i);
}

TEST(PointKdTree, AHintedSearchFindsTheNearestPointFromAnyHint) {
  const std::vector<Vec3> points = random_points(2000, 3);
  const PointKdTree tree(points);
  const std::vector<Vec3> queries = random_points(200, 9);
  for (size_t n = 0; n < queries.size(); ++n) {
    double expected = 0;
    const uint32_t nearest = tree.nearest(queries[n], &expected);
    // Hints: the answer itself, a neighbour of it, and points far away.
    for (uint32_t hint :
         {nearest, tree.knn(points[nearest], 5)[4], uint32_t(n * 7 % 2000), uint32_t(1999 - n)}) {
      double d2 = -1;
      EXPECT_EQ(tree.nearest(queries[n], hint, &d2), nearest) << "query " << n << " hint " << hint;
      EXPECT_EQ(d2, expected);
    }
  }
}

TEST(Normals, PcaWithMstOrientationMatchesTheSurface) {
  struct Case {
    const char* name;
    HalfedgeMesh surface;
    std::function<Vec3(const Vec3&)> truth;
  };
  Case cases[] = {{"sphere", make_icosphere(1.0, 5), [](const Vec3& p) { return p.normalized(); }},
                  {"torus", make_torus(1.0, 0.4, 192, 96), torus_normal}};
  Progress progress;
  for (const Case& c : cases) {
    SurfaceSampleParams sample;
    sample.count = 20000;
    sample.with_normals = false;
    const HalfedgeMesh cloud = sample_surface(c.surface, sample);
    NormalReport report;
    const std::vector<Vec3> normals = estimate_normals(cloud, {}, progress, &report);
    const auto [mean_angle, inward] = compare_normals(cloud, normals, c.truth);
    EXPECT_LT(mean_angle, 5.0) << c.name;
    EXPECT_EQ(inward, 0u) << c.name << ": every normal points out";
    EXPECT_EQ(report.trees, 1u) << c.name;
    RecordProperty(std::string(c.name) + "_mean_angle_degrees", std::to_string(mean_angle));

    NormalParams toward_centre;
    toward_centre.orient = NormalOrientation::Viewpoint;
    toward_centre.viewpoint = Vec3::Zero();
    if (std::string(c.name) == "sphere") {
      const auto [angle, in] =
          compare_normals(cloud, estimate_normals(cloud, toward_centre, progress), c.truth);
      EXPECT_EQ(in, cloud.n_vertices()) << "all toward the centre";
      EXPECT_LT(angle, 5.0);
    }
  }
}

TEST(Normals, TheOrientationDoesNotJumpAcrossThinParts) {
  // The bunny's own 1,839 vertices: sparse, with ears thinner than a neighbourhood, where the
  // two sides' normals are parallel and opposite. Orientation by normal agreement alone flips
  // 49 of them (2.7%) into the ears.
  const HalfedgeMesh bunny = make_bunny();
  HalfedgeMesh cloud;
  for (VertexId v : bunny.vertices()) cloud.new_vertex(bunny.position(v));
  Progress progress;
  const std::vector<Vec3> estimated = estimate_normals(cloud, {}, progress);
  const std::vector<Vec3> truth = vertex_normals(bunny);
  size_t inward = 0;
  for (VertexId v : bunny.vertices()) inward += estimated[v.idx()].dot(truth[v.idx()]) < 0;
  EXPECT_LE(inward, 9u) << "of " << bunny.n_vertices();
}

TEST(Normals, DegenerateNeighbourhoodsAndTinyCloudsAreRefused) {
  Progress progress;
  std::vector<Vec3> line;
  for (int i = 0; i < 50; ++i) line.emplace_back(i, 0, 0);
  EXPECT_NE(error_of([&] { estimate_normals(cloud_of(line), {}, progress); }).find("no spread"),
            std::string::npos);
  const std::vector<Vec3> same(40, Vec3(1, 2, 3));
  EXPECT_NE(error_of([&] { estimate_normals(cloud_of(same), {}, progress); }).find("duplicate"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              estimate_normals(cloud_of({Vec3(0, 0, 0), Vec3(1, 0, 0)}), {}, progress);
            }).find("at least 3 points"),
            std::string::npos);
}

TEST(Downsample, OnePointPerOccupiedVoxel) {
  // 1000 points on a 10^3 lattice, each twice: voxels of one lattice cell keep 1000 points,
  // at the lattice positions.
  std::vector<Vec3> points;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i)
        for (int copy = 0; copy < 2; ++copy) points.emplace_back(i + 0.5, j + 0.5, k + 0.5);
  HalfedgeMesh cloud = cloud_of(points);
  auto n = cloud.add_vertex_property<Vec3>("v:normal");
  for (VertexId v : cloud.vertices()) n[v] = Vec3(0, 0, v.idx() % 2 ? 1.0 : -1.0);
  const HalfedgeMesh out = voxel_downsample(cloud, {1.0});
  EXPECT_EQ(out.n_vertices(), 1000u);
  const auto normal = out.get_vertex_property<Vec3>("v:normal");
  ASSERT_TRUE(normal);
  for (VertexId v : out.vertices()) {
    const Vec3 p = out.position(v);
    EXPECT_NEAR(p.x() - std::floor(p.x()), 0.5, 1e-12);
    EXPECT_NEAR(std::abs(normal[v].z()), 1.0, 1e-12)
        << "opposite normals in a cell are aligned first";
  }
  EXPECT_EQ(voxel_downsample(cloud, {2.0}).n_vertices(), 125u);
}

TEST(Outliers, StatisticalAndRadiusRemovalFindScatteredPoints) {
  SurfaceSampleParams sample;
  sample.count = 10000;
  HalfedgeMesh cloud = sample_surface(make_icosphere(1.0, 4), sample);
  Random rng(5);
  for (int i = 0; i < 100; ++i)  // scattered points between radius 1.3 and 3
    cloud.new_vertex(Vec3(rng.normal(), rng.normal(), rng.normal()).normalized() *
                     rng.uniform(1.3, 3));
  Progress progress;
  for (OutlierMethod method : {OutlierMethod::Statistical, OutlierMethod::Radius}) {
    OutlierParams params;
    params.method = method;
    params.radius = 0.08;
    const std::vector<char> keep = find_inliers(cloud, params, progress);
    size_t lost_inliers = 0, kept_outliers = 0;
    for (VertexId v : cloud.vertices()) {
      if (v.idx() < 10000)
        lost_inliers += !keep[v.idx()];
      else
        kept_outliers += keep[v.idx()];
    }
    EXPECT_LE(kept_outliers, 5u) << int(method);
    EXPECT_LT(lost_inliers, 100u) << int(method);
  }
}

TEST(Subsample, PoissonDiscKeepsTheCountAndSpreadsEvenly) {
  SurfaceSampleParams sample;
  sample.count = 20000;
  const HalfedgeMesh dense = sample_surface(make_icosphere(1.0, 4), sample);
  Progress progress;
  auto nearest_spacing = [](const HalfedgeMesh& cloud) {  // the smallest nearest-neighbour gap
    const std::vector<Vec3> p = checked_points(cloud, 2, "test");
    const PointKdTree tree(p);
    double smallest = INFINITY;
    uint32_t i2[2];
    double d2[2];
    for (const Vec3& q : p) {
      tree.knn(q, 2, i2, d2);
      smallest = std::min(smallest, std::sqrt(d2[1]));
    }
    return smallest;
  };
  SubsampleParams params;
  params.count = 2000;
  params.method = SubsampleMethod::PoissonDisc;
  params.surface_area = 4 * M_PI;
  const HalfedgeMesh blue = keep_points(dense, subsample(dense, params, progress));
  params.method = SubsampleMethod::Random;
  const HalfedgeMesh white = keep_points(dense, subsample(dense, params, progress));
  EXPECT_EQ(blue.n_vertices(), 2000u);
  EXPECT_EQ(white.n_vertices(), 2000u);
  EXPECT_TRUE(blue.has_vertex_property("v:normal"));
  // The disc radius of 2000 points on the unit sphere is about 0.042; blue noise keeps its
  // points well apart, white noise does not.
  EXPECT_GT(nearest_spacing(blue), 0.03);
  EXPECT_LT(nearest_spacing(white), 0.01);
}

TEST(PointOperations, RunOnCloudsAndRefuseMeshesOrBadParameters) {
  Model cloud{make_sample("points-sphere"), {}};
  Progress progress;
  const Operation& normals = registry().get("points.normals");
  const OpResult r =
      run_operation(cloud, normals, normals.parse(nlohmann::json::object()), progress);
  EXPECT_EQ(r.figures["points"], 20000);
  EXPECT_TRUE(cloud.mesh.has_vertex_property("v:normal"));
  const Operation& down = registry().get("points.downsample");
  run_operation(cloud, down, down.parse(nlohmann::json{{"voxel_ratio", 0.05}}), progress);
  EXPECT_LT(cloud.mesh.n_vertices(), 5000u);
  Model mesh{make_icosphere(1.0, 3), {}};
  EXPECT_NE(error_of([&] {
              run_operation(mesh, down, down.parse(nlohmann::json::object()), progress);
            }).find("point cloud"),
            std::string::npos);
  const Operation& sample = registry().get("points.sample");
  run_operation(mesh, sample, sample.parse(nlohmann::json{{"count", 500}}), progress);
  EXPECT_EQ(mesh.mesh.n_vertices(), 500u);
  EXPECT_EQ(mesh.mesh.n_faces(), 0u);
  const Operation& outliers = registry().get("points.remove_outliers");
  Model tiny{cloud_of({Vec3(0, 0, 0)}), {}};
  EXPECT_NE(error_of([&] {
              run_operation(tiny, outliers, outliers.parse(nlohmann::json::object()), progress);
            }).find("at least 2 points"),
            std::string::npos);
}
