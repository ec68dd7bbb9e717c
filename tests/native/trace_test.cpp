// Traces (core/ops/trace.h): bounded and evenly spread, and replaying an operation's trace
// gives the model its untraced run gives.
#include <gtest/gtest.h>

#include <algorithm>

#include <numeric>

#include "core/geometry/random.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

// The same vertices (positions to the bit) and the same faces, in order.
void expect_same_mesh(const HalfedgeMesh& a, const HalfedgeMesh& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (VertexId v : a.vertices()) ASSERT_EQ(a.position(v), b.position(v)) << v.idx();
  // The same cycle of vertices, from whichever corner each mesh starts it.
  for (FaceId f : a.faces()) {
    std::vector<int> fa, fb;
    for (VertexId v : a.vertices(f)) fa.push_back(v.idx());
    for (VertexId v : b.vertices(f)) fb.push_back(v.idx());
    std::rotate(fa.begin(), std::min_element(fa.begin(), fa.end()), fa.end());
    std::rotate(fb.begin(), std::min_element(fb.begin(), fb.end()), fb.end());
    ASSERT_EQ(fa, fb) << f.idx();
  }
}

// The noisy bunny with a hole cut in it: open, uneven.
HalfedgeMesh open_noisy_bunny() {
  HalfedgeMesh mesh = make_sample("noisy-bunny");
  const Vec3 centre = mesh.position(VertexId(0));
  std::vector<FaceId> cut;
  for (FaceId f : mesh.faces())
    for (VertexId v : mesh.vertices(f))
      if ((mesh.position(v) - centre).norm() < 0.8) {
        cut.push_back(f);
        break;
      }
  for (FaceId f : cut) mesh.delete_face(f);
  mesh.garbage_collection();
  return mesh;
}

}  // namespace

TEST(Trace, KeepsAtMostItsCapEvenlySpread) {
  Trace trace;
  trace.enabled = true;
  size_t made = 0;
  for (int i = 0; i < 5000; ++i)
    trace.offer([&] {
      ++made;
      TraceStep s;
      s.note = std::to_string(i);
      return s;
    });
  EXPECT_EQ(trace.offered(), 5000u);
  const auto& steps = trace.steps();
  ASSERT_LE(steps.size(), Trace::kMaxSteps);
  ASSERT_GT(steps.size(), Trace::kMaxSteps / 2);
  EXPECT_LT(made, 3 * Trace::kMaxSteps);  // steps that could not be kept were not made
  const size_t stride = steps[1].index - steps[0].index;
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].index, i * stride);
    EXPECT_EQ(steps[i].note, std::to_string(steps[i].index));
  }
  EXPECT_EQ(trace.step_at(stride + 1).index, stride);
  EXPECT_EQ(trace.step_at(99999).index, steps.back().index);
  Trace off;
  off.offer([&] { return TraceStep{}; });
  EXPECT_EQ(off.offered(), 0u);
}

TEST(Trace, QemReplaysToTheUntracedResultAtEveryFaceCount) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "torus 40k" : "open noisy bunny");
    const HalfedgeMesh input = big ? make_torus(1.0, 0.4, 200, 100) : open_noisy_bunny();
    Model plain{input, {}}, traced{input, {}};
    if (big) {
      run_op(plain, "mesh.triangulate", {});
      traced = plain;
    }
    const std::vector<std::pair<std::string, std::string>> params = {{"target_ratio", "0.1"}};
    const OpResult a = run_op(plain, "simplify.qem", params);
    auto with_trace = params;
    with_trace.emplace_back("trace", "true");
    const OpResult b = run_op(traced, "simplify.qem", with_trace);
    EXPECT_FALSE(a.trace.enabled);
    ASSERT_TRUE(b.trace.enabled);
    expect_same_mesh(plain.mesh, traced.mesh);  // tracing changes nothing
    const Trace& trace = b.trace;
    EXPECT_EQ(trace.offered(), b.figures.at("collapses").get<size_t>());
    ASSERT_LE(trace.steps().size(), Trace::kMaxSteps);
    ASSERT_TRUE(trace.replays_any_step);
    // The last collapse replayed is the result; a step's model has the faces it says.
    expect_same_mesh(trace.model_at(trace.offered() - 1), plain.mesh);
    for (size_t k : {size_t(0), trace.steps().size() / 3, trace.steps().size() - 1}) {
      const TraceStep& s = trace.steps()[k];
      EXPECT_EQ(trace.model_at(s.index).n_faces(), s.values.at("faces").get<size_t>());
      EXPECT_EQ(s.overlay.segment_count(), 2u);
    }
    // Backwards and forwards again (the replay restarts, then resumes).
    const size_t middle = trace.offered() / 2;
    const HalfedgeMesh there = trace.model_at(middle);
    trace.model_at(3);
    expect_same_mesh(trace.model_at(middle), there);
    // A closed mesh loses two faces a collapse.
    if (big) {
      EXPECT_EQ(there.n_faces(), b.figures.at("faces_before").get<size_t>() - 2 * (middle + 1));
    }
  }
}

TEST(Trace, SubdivisionLevelsEndInTheUntracedResult) {
  const HalfedgeMesh input = open_noisy_bunny();
  for (const char* scheme : {"subdivide.loop", "subdivide.catmull_clark", "subdivide.sqrt3"}) {
    SCOPED_TRACE(scheme);
    Model plain{input, {}}, traced{input, {}};
    run_op(plain, scheme, {{"levels", "3"}});
    const OpResult r = run_op(traced, scheme, {{"levels", "3"}, {"trace", "true"}});
    expect_same_mesh(plain.mesh, traced.mesh);
    const Trace& trace = r.trace;
    ASSERT_EQ(trace.offered(), 4u);  // the input and three levels
    expect_same_mesh(trace.model_at(0), input);
    expect_same_mesh(trace.model_at(3), plain.mesh);
    for (const TraceStep& s : trace.steps())
      EXPECT_EQ(trace.model_at(s.index).n_faces(), s.values.at("faces").get<size_t>());
    EXPECT_LT(trace.model_at(1).n_faces(), trace.model_at(2).n_faces());
  }
}

TEST(Trace, IcpIterationsDrawTheirPairsAndEndAtTheResultPose) {
  // A noisy simulated scan of the bunny, turned and shifted, pulled back onto the bunny with
  // the farthest pairs trimmed (it sees only one side).
  Model target{make_sample("bunny"), {}};
  HalfedgeMesh scan = make_sample("scan-bunny");
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.12, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  for (VertexId v : scan.vertices())
    scan.position(v) = turn * scan.position(v) + Vec3(0.2, -0.1, 0.15);
  const ModelResolver resolver = [&](const std::string&) -> const Model& { return target; };
  const Operation& icp = registry().get("register.icp");
  const auto params = [&](bool traced) {
    std::vector<std::pair<std::string, std::string>> p = {{"target", "bunny"},
                                                          {"trim_fraction", "0.2"}};
    if (traced) p.emplace_back("trace", "true");
    return icp.parse(p);
  };
  Model plain{scan, {}}, traced{scan, {}};
  const OpResult a = run_operation(plain, icp, params(false), quiet, &resolver);
  const OpResult b = run_operation(traced, icp, params(true), quiet, &resolver);
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = b.trace;
  const auto rms = a.figures.at("rms_per_iteration").get<std::vector<double>>();
  ASSERT_EQ(trace.offered(), rms.size());
  ASSERT_GT(trace.offered(), 3u);
  expect_same_mesh(trace.model_at(trace.offered() - 1), plain.mesh);
  for (size_t k = 0; k < trace.steps().size(); ++k) {
    const TraceStep& s = trace.steps()[k];
    EXPECT_NEAR(s.values.at("rms_ratio").get<double>(), rms[k], 1e-15);
    // A fifth of the pairs trimmed each iteration, drawn marked; the rest plain.
    const size_t pairs = s.values.at("pairs").get<size_t>(),
                 rejected = s.values.at("rejected").get<size_t>();
    EXPECT_NEAR(double(rejected) / double(pairs + rejected), 0.2, 0.01);
    size_t marked = 0, plain_segments = 0;
    double shortest_marked = INFINITY, longest_plain = 0;  // trimmed: the farthest pairs
    for (size_t at = 0; at < s.overlay.segments.size(); at += Overlay::kSegmentStride) {
      const float* g = &s.overlay.segments[at];
      const double length = (Vec3(g[0], g[1], g[2]) - Vec3(g[3], g[4], g[5])).norm();
      if (g[6] == Overlay::kMarked) {
        ++marked;
        shortest_marked = std::min(shortest_marked, length);
      } else {
        ++plain_segments;
        longest_plain = std::max(longest_plain, length);
      }
    }
    EXPECT_GE(shortest_marked, longest_plain * (1 - 1e-6));
    EXPECT_GT(marked, 500u);
    EXPECT_GT(plain_segments, 2000u);
    EXPECT_LE(plain_segments, 4000u);
  }
  // The first iteration's model is the input as it was (the pose starts at the identity).
  expect_same_mesh(trace.model_at(0), scan);
}

TEST(Trace, FlipsReplayAndCountTheirValencesAsTheyGo) {
  // The open noisy bunny flipped toward valence 6: many flips, a histogram to keep up.
  const HalfedgeMesh input = open_noisy_bunny();
  Model plain{input, {}}, traced{input, {}};
  run_op(plain, "optimize.flips", {{"energy", "valence"}});
  const OpResult r = run_op(traced, "optimize.flips", {{"energy", "valence"}, {"trace", "true"}});
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = r.trace;
  ASSERT_EQ(trace.offered(), r.figures.at("flips").get<size_t>());
  ASSERT_GT(trace.offered(), 100u);
  expect_same_mesh(trace.model_at(trace.offered() - 1), plain.mesh);
  for (size_t k : {size_t(0), trace.steps().size() / 2, trace.steps().size() - 1}) {
    const TraceStep& s = trace.steps()[k];
    const HalfedgeMesh then = trace.model_at(s.index);
    std::vector<size_t> count(13, 0);
    for (VertexId v : then.vertices()) ++count[std::min<size_t>(12, then.valence(v))];
    EXPECT_EQ(s.values.at("valence_histogram").get<std::vector<size_t>>(), count) << k;
    // The new diagonal is an edge of the mesh after the flip; the old one is not.
    const float* g = s.overlay.segments.data();
    auto is_edge = [&](const float* p, const float* q) {
      for (EdgeId e : then.edges()) {
        const Vec3 a = then.position(then.vertex(e, 0)), b = then.position(then.vertex(e, 1));
        const Vec3 x(p[0], p[1], p[2]), y(q[0], q[1], q[2]);
        if (((a - x).norm() < 1e-5 && (b - y).norm() < 1e-5) ||
            ((a - y).norm() < 1e-5 && (b - x).norm() < 1e-5))
          return true;
      }
      return false;
    };
    EXPECT_FALSE(is_edge(g, g + 3));
    EXPECT_TRUE(is_edge(g + 7, g + 10));
  }
}

TEST(Trace, RemeshingPassesEndInTheUntracedResult) {
  const HalfedgeMesh input = open_noisy_bunny();
  Model plain{input, {}}, traced{input, {}};
  const std::vector<std::pair<std::string, std::string>> params = {{"iterations", "4"},
                                                                   {"edge_length_ratio", "0.02"}};
  const OpResult a = run_op(plain, "remesh.isotropic", params);
  auto with = params;
  with.emplace_back("trace", "true");
  const OpResult b = run_op(traced, "remesh.isotropic", with);
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = b.trace;
  ASSERT_EQ(trace.offered(), 5u);  // four iterations and the regularization
  expect_same_mesh(trace.model_at(4), plain.mesh);
  size_t splits = 0, collapses = 0, flips = 0;
  for (const TraceStep& s : trace.steps()) {
    splits += s.values.at("splits").get<size_t>();
    collapses += s.values.at("collapses").get<size_t>();
    flips += s.values.at("flips").get<size_t>();
    EXPECT_EQ(trace.model_at(s.index).n_faces(), s.values.at("faces").get<size_t>());
  }
  EXPECT_EQ(splits, a.figures.at("splits").get<size_t>());
  EXPECT_EQ(collapses, a.figures.at("collapses").get<size_t>());
  EXPECT_EQ(flips, a.figures.at("flips").get<size_t>());
  // The valences gather at 6 as the passes go.
  const auto six = [&](size_t k) {
    const auto h = trace.steps()[k].values.at("valence_histogram").get<std::vector<size_t>>();
    return double(h[6]) / double(std::accumulate(h.begin(), h.end(), size_t(0)));
  };
  EXPECT_GT(six(4), six(0));
  EXPECT_GT(six(4), 0.7);  // an open mesh: its boundary aims at valence 4
}

TEST(Trace, MarchingCubesSlabsBuildTheSurfaceSlabBySlab) {
  // The signed distance of a noisy, uneven range scan (normals estimated), slab by slab.
  const HalfedgeMesh scan = make_sample("scan-torus");
  Model plain{scan, {}}, traced{scan, {}};
  run_op(plain, "iso.marching_cubes", {{"resolution", "40"}});
  const OpResult r =
      run_op(traced, "iso.marching_cubes", {{"resolution", "40"}, {"trace", "true"}});
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = r.trace;
  ASSERT_GT(trace.offered(), 12u);  // the torus is flat: fewer slabs across z
  size_t crossed = 0;
  for (const TraceStep& s : trace.steps()) {
    // The surface so far has the triangles made so far; every crossed cell is drawn.
    EXPECT_EQ(trace.model_at(s.index).n_faces(), s.values.at("triangles").get<size_t>());
    EXPECT_EQ(s.overlay.box_count(), s.values.at("cells_crossed").get<size_t>());
    crossed += s.overlay.box_count();
    size_t counted = 0;
    for (const auto& [c, n] : s.values.at("cases").items()) {
      const int bits = std::stoi(c);
      EXPECT_TRUE(bits > 0 && bits < 255);  // a crossed cell has corners on both sides
      counted += n.get<size_t>();
    }
    EXPECT_LE(counted, s.values.at("cells_crossed").get<size_t>());
  }
  EXPECT_GT(crossed, 1000u);
  EXPECT_EQ(trace.model_at(trace.offered() - 1).n_faces(), plain.mesh.n_faces());
}

TEST(Trace, LevelSetFrontsEndInTheResult) {
  const HalfedgeMesh scan = make_sample("scan-bunny");
  const std::vector<std::pair<std::string, std::string>> params = {{"resolution", "40"},
                                                                   {"iterations", "25"}};
  Model plain{scan, {}}, traced{scan, {}};
  run_op(plain, "recon.level_set", params);
  auto with = params;
  with.emplace_back("trace", "true");
  const OpResult r = run_op(traced, "recon.level_set", with);
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = r.trace;
  ASSERT_EQ(trace.offered(), 26u);  // the start and 25 steps (the last not on the stride)
  size_t fronts = 0;
  for (const TraceStep& s : trace.steps()) {
    if (!s.values.contains("front_faces")) continue;
    ++fronts;
    EXPECT_EQ(trace.model_at(s.index).n_faces(), s.values.at("front_faces").get<size_t>());
  }
  EXPECT_GE(fronts, 12u);
  EXPECT_EQ(trace.model_at(25).n_faces(), plain.mesh.n_faces());
  // The front moves: the start and the end differ.
  EXPECT_NE(trace.steps().front().values.at("inside_nodes"),
            trace.steps().back().values.at("inside_nodes"));
}

TEST(Trace, DelaunayInsertionsShowTheTriangulationOfThePointsSoFar) {
  // A scanned terrain: uneven points on a bumpy height field with noise, seen from above.
  Random random(41);
  HalfedgeMesh terrain;
  for (int i = 0; i < 3000; ++i) {
    const double x = random.uniform(-1, 1), y = random.uniform(-1, 1) * (x > 0 ? 1 : 0.4);
    terrain.new_vertex(
        Vec3(x, y, 0.2 * std::sin(3 * x) * std::cos(2 * y) + 0.003 * random.uniform()));
  }
  Model plain{terrain, {}}, traced{terrain, {}};
  run_op(plain, "delaunay.triangulate", {{"plane", "xy"}});
  const OpResult r = run_op(traced, "delaunay.triangulate", {{"plane", "xy"}, {"trace", "true"}});
  expect_same_mesh(plain.mesh, traced.mesh);
  const Trace& trace = r.trace;
  ASSERT_EQ(trace.offered(), 3000u);
  expect_same_mesh(trace.model_at(2999), plain.mesh);
  for (size_t count : {size_t(3), size_t(40), size_t(1234)}) {
    const HalfedgeMesh then = trace.model_at(count - 1);
    ASSERT_EQ(then.n_vertices(), count);
    size_t hull = 0;
    for (VertexId v : then.vertices()) hull += then.is_boundary(v);
    EXPECT_EQ(then.n_faces(), 2 * count - 2 - hull);  // a triangulation of all of them
    // The points the steps say were inserted by then are its vertices.
    for (const TraceStep& s : trace.steps()) {
      if (s.index >= count) break;
      const Vec3 p = terrain.position(VertexId(s.values.at("point").get<uint32_t>()));
      bool found = false;
      for (VertexId v : then.vertices()) found = found || then.position(v) == p;
      EXPECT_TRUE(found) << s.index;
    }
    // Empty circumcircles, in the plane the points are seen in.
    for (FaceId f : then.faces()) {
      std::vector<Vec2> c;
      for (VertexId v : then.vertices(f)) c.push_back(then.position(v).head<2>());
      const Vec2 a = c[1] - c[0], b = c[2] - c[0];
      const double d = 2 * (a.x() * b.y() - a.y() * b.x());
      const Vec2 centre = c[0] + Vec2(b.y() * a.squaredNorm() - a.y() * b.squaredNorm(),
                                      a.x() * b.squaredNorm() - b.x() * a.squaredNorm()) /
                                     d;
      const double radius = (centre - c[0]).norm();
      for (VertexId v : then.vertices())
        ASSERT_GE((then.position(v).head<2>() - centre).norm(), radius * (1 - 1e-9));
    }
  }
}
