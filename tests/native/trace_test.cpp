// Traces (core/ops/trace.h): bounded and evenly spread, and replaying an operation's trace
// gives the model its untraced run gives.
#include <gtest/gtest.h>

#include "core/geometry/random.h"
#include "core/ops/registry.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

Progress quiet;

OpResult run(Model& m, const std::string& name,
             std::vector<std::pair<std::string, std::string>> params) {
  const Operation& o = registry().get(name);
  return run_operation(m, o, o.parse(params), quiet);
}

// The same vertices (positions to the bit) and the same faces, in order.
void expect_same_mesh(const HalfedgeMesh& a, const HalfedgeMesh& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (VertexId v : a.vertices()) ASSERT_EQ(a.position(v), b.position(v)) << v.idx();
  for (FaceId f : a.faces()) {
    std::vector<int> fa, fb;
    for (VertexId v : a.vertices(f)) fa.push_back(v.idx());
    for (VertexId v : b.vertices(f)) fb.push_back(v.idx());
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
      run(plain, "mesh.triangulate", {});
      traced = plain;
    }
    const std::vector<std::pair<std::string, std::string>> params = {{"target_ratio", "0.1"}};
    const OpResult a = run(plain, "simplify.qem", params);
    auto with_trace = params;
    with_trace.emplace_back("trace", "true");
    const OpResult b = run(traced, "simplify.qem", with_trace);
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
