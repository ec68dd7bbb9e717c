// Every operation, with its defaults, on the inputs real files bring: isolated vertices,
// zero-area and duplicate faces, non-manifold fans (split on load, as a file's would be),
// coordinates near the ends of double precision, a single triangle, two components, polygons
// with a hundred sides, and clouds that are a point, a line or a plane. Each run either gives a
// valid mesh whose positions, normals and figures are all finite numbers, and whose fields hold
// finite numbers or NaN (a field's "no value here", drawn grey: the curvature of a boundary
// vertex, the quality of a polygon that is not a triangle), or fails with Polylab's own error,
// a message, and the model exactly as it was.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/geometry/random.h"
#include "core/mesh/build.h"
#include "core/mesh/stats.h"
#include "core/mesh/validity.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

struct AwkwardInput {
  std::string name;
  PolygonSoup soup;
};

PolygonSoup sphere_soup(int subdivisions, double scale = 1.0, Vec3 offset = Vec3::Zero()) {
  PolygonSoup soup = to_soup(make_icosphere(1.0, subdivisions));
  for (Vec3& p : soup.positions) p = p * scale + offset;
  return soup;
}

void append(PolygonSoup& to, const PolygonSoup& from) {
  const uint32_t base = uint32_t(to.positions.size());
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  for (size_t f = 0; f < from.num_faces(); ++f) {
    std::vector<uint32_t> face;
    for (uint32_t c = from.face_offsets[f]; c < from.face_offsets[f + 1]; ++c)
      face.push_back(base + from.face_vertices[c]);
    to.add_face(face.begin(), face.end());
  }
}

// A regular n-gon of radius 1 in the plane z = height; its vertices are appended to soup.
std::vector<uint32_t> ngon(PolygonSoup& soup, int n, double height) {
  std::vector<uint32_t> ring;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    ring.push_back(uint32_t(soup.positions.size()));
    soup.positions.emplace_back(std::cos(a), std::sin(a), height);
  }
  return ring;
}

std::vector<AwkwardInput> awkward_meshes() {
  std::vector<AwkwardInput> inputs;
  {
    PolygonSoup s;
    s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    s.add_face({0, 1, 2});
    inputs.push_back({"a single triangle", s});
  }
  {
    PolygonSoup s = sphere_soup(2);
    for (int k = 0; k < 4; ++k) s.positions.emplace_back(3 + k, 0, 0);
    inputs.push_back({"isolated vertices", s});
  }
  {
    // A grid with one row pulled onto the next (zero-area triangles along it) and a needle.
    PolygonSoup s = to_soup(make_grid(8, 8, 1.0, 1.0, false));
    for (Vec3& p : s.positions)
      if (std::abs(p.y() - 0.5) < 1e-9) p.y() = 0.625;
    const uint32_t a = uint32_t(s.positions.size());
    s.positions.insert(s.positions.end(), {{2, 0, 0}, {3, 0, 0}, {2.5, 0, 0}});
    s.add_face({a, a + 1, a + 2});
    inputs.push_back({"zero-area faces", s});
  }
  {
    PolygonSoup s = sphere_soup(2);
    const std::vector<uint32_t> first(s.face_vertices.begin(), s.face_vertices.begin() + 6);
    s.add_face({first[0], first[1], first[2]});  // the same face again
    s.add_face({first[5], first[4], first[3]});  // a face again, reversed
    inputs.push_back({"duplicate faces", s});
  }
  {
    // Two closed tetrahedra sharing a vertex, and three triangles on one edge.
    PolygonSoup s;
    s.positions = {{0, 0, 0},  {1, 0, 0}, {0, 1, 0}, {0, 0, 1},   {-1, 0, 0},   {0, -1, 0},
                   {0, 0, -1}, {3, 0, 0}, {4, 0, 0}, {3.5, 1, 0}, {3.5, -1, 0}, {3.5, 0, 1}};
    for (auto f : std::vector<std::array<uint32_t, 3>>{{0, 2, 1},
                                                       {0, 1, 3},
                                                       {0, 3, 2},
                                                       {1, 2, 3},
                                                       {0, 4, 5},
                                                       {0, 6, 4},
                                                       {0, 5, 6},
                                                       {4, 6, 5},
                                                       {7, 8, 9},
                                                       {8, 7, 10},
                                                       {7, 8, 11}})
      s.add_face({f[0], f[1], f[2]});
    inputs.push_back({"non-manifold fans", s});
  }
  inputs.push_back({"coordinates near 1e308", sphere_soup(2, 1e308)});
  inputs.push_back({"coordinates near 1e-300", sphere_soup(2, 1e-300)});
  {
    PolygonSoup s = sphere_soup(2);
    append(s, sphere_soup(1, 0.5, Vec3(4, 0, 0)));
    inputs.push_back({"two disjoint components", s});
  }
  {
    // A closed prism over a 100-gon: two 100-sided caps and a hundred quads.
    PolygonSoup s;
    const std::vector<uint32_t> bottom = ngon(s, 100, 0), top = ngon(s, 100, 1);
    s.add_face(bottom.rbegin(), bottom.rend());
    s.add_face(top.begin(), top.end());
    for (int k = 0; k < 100; ++k) {
      const int n = (k + 1) % 100;
      s.add_face({bottom[size_t(k)], bottom[size_t(n)], top[size_t(n)], top[size_t(k)]});
    }
    inputs.push_back({"a prism with 100-sided caps", s});
  }
  {
    PolygonSoup s;
    const std::vector<uint32_t> ring = ngon(s, 100, 0);
    s.add_face(ring.begin(), ring.end());
    inputs.push_back({"one 100-sided polygon", s});
  }
  return inputs;
}

std::vector<AwkwardInput> awkward_clouds() {
  std::vector<AwkwardInput> inputs;
  auto cloud = [](std::vector<Vec3> points) {
    PolygonSoup s;
    s.positions = std::move(points);
    return s;
  };
  Random rng(7);
  std::vector<Vec3> sphere, line, plane, doubled, clusters;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    sphere.push_back(p);
    doubled.push_back(p);
    doubled.push_back(p);
    clusters.push_back(Vec3(p * 0.1 + Vec3(i % 2 ? 0 : 100, 0, 0)));
    line.emplace_back(i * 0.01, 0, 0);
    plane.emplace_back((i % 20) * 0.05, (i / 20) * 0.05, 0);
  }
  inputs.push_back({"one point", cloud({{1, 2, 3}})});
  inputs.push_back({"three points", cloud({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})});
  inputs.push_back({"every point twice", cloud(doubled)});
  inputs.push_back({"points on a line", cloud(line)});
  inputs.push_back({"points on a plane", cloud(plane)});
  inputs.push_back({"two clusters far apart", cloud(clusters)});
  std::vector<Vec3> huge = sphere, tiny = sphere;
  for (Vec3& p : huge) p *= 1e308;
  for (Vec3& p : tiny) p *= 1e-300;
  inputs.push_back({"coordinates near 1e308", cloud(huge)});
  inputs.push_back({"coordinates near 1e-300", cloud(tiny)});
  return inputs;
}

bool same_model(const HalfedgeMesh& a, const HalfedgeMesh& b) {
  return a.n_vertices() == b.n_vertices() && a.n_faces() == b.n_faces() &&
         a.positions() == b.positions();
}

// Runs op on each input and says, per input, what went wrong (nothing when all is sound).
void expect_sound_on(const Operation& op, const std::vector<AwkwardInput>& inputs) {
  for (const AwkwardInput& input : inputs) {
    SCOPED_TRACE(op.name + " on " + input.name);
    BuildResult built = build_mesh(input.soup);
    Model model{std::move(built.mesh), built.report};
    const Model original = model;
    const ModelResolver resolver = [&](const std::string&) -> const Model& { return original; };
    nlohmann::json params = nlohmann::json::object();
    for (const ParamSpec& p : op.params)
      if (p.type == ParamType::Model) params[p.name] = "original";
    Progress progress;
    try {
      const OpResult result = run_operation(model, op, op.parse(params), progress, &resolver);
      const std::string problem = result_problem(model.mesh, result);
      EXPECT_EQ(problem, "");
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()), "");
      EXPECT_TRUE(same_model(model.mesh, original.mesh)) << "the model changed on: " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a Polylab error: " << e.what();
    }
  }
}

}  // namespace

TEST(AwkwardInputs, EveryMeshOperationGivesASoundResultOrAClearError) {
  const std::vector<AwkwardInput> meshes = awkward_meshes();
  for (const Operation& op : registry().all())
    if (op.input != InputKind::PointCloud) expect_sound_on(op, meshes);
}

TEST(AwkwardInputs, EveryCloudOperationGivesASoundResultOrAClearError) {
  const std::vector<AwkwardInput> clouds = awkward_clouds();
  for (const Operation& op : registry().all())
    if (op.input != InputKind::Mesh) expect_sound_on(op, clouds);
}

// `polylab info` and the web panel: every figure is a number, or the model is refused with a
// message (coordinates near 1e308 give areas past the double range, which JSON would print as
// null).
TEST(AwkwardInputs, StatisticsAreNumbersOrAClearError) {
  std::vector<AwkwardInput> inputs = awkward_meshes();
  for (AwkwardInput& cloud_input : awkward_clouds()) inputs.push_back(std::move(cloud_input));
  int refused = 0;
  for (const AwkwardInput& input : inputs) {
    SCOPED_TRACE(input.name);
    const BuildResult built = build_mesh(input.soup);
    try {
      const std::string json = stats_to_json(compute_stats(built.mesh, built.report));
      EXPECT_EQ(json.find("null"), std::string::npos) << json;
    } catch (const InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find("overflows double precision"), std::string::npos)
          << e.what();
      EXPECT_NE(input.name.find("1e308"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(refused, 2);  // the mesh and the cloud near 1e308
}
