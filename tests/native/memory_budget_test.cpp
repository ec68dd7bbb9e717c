// Operations whose result grows with their parameters are refused before they start when their
// estimated peak would not fit (core/memory_budget.h): the browser's 4 GB, here a budget of
// 500 MB set for the test.
#include "core/memory_budget.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "core/samples/samples.h"
#include "test_util.h"

namespace polylab {
namespace {

struct Case {
  std::string sample, operation;
  std::vector<std::pair<std::string, std::string>> too_much, fits;
};

TEST(MemoryBudget, OperationsThatWouldNotFitAreRefusedWithTheEstimateBeforeTheyStart) {
  const MemoryBudget saved = memory_budget();
  set_memory_budget({[] { return 500.0 * (1 << 20); }, "the test's budget"});
  const std::vector<Case> cases = {
      {"bunny", "subdivide.loop", {{"levels", "5"}}, {{"levels", "2"}}},
      {"bunny", "subdivide.sqrt3", {{"levels", "7"}}, {{"levels", "2"}}},
      {"cube", "subdivide.catmull_clark", {{"levels", "6"}}, {{"levels", "1"}}},
      {"bunny", "iso.marching_cubes", {{"resolution", "400"}}, {{"resolution", "32"}}},
      {"bunny", "iso.dual_contouring", {{"resolution", "400"}}, {{"resolution", "32"}}},
      {"points-bunny", "recon.level_set", {{"resolution", "400"}}, {{"resolution", "24"}}},
      {"points-bunny", "recon.rbf", {{"resolution", "400"}}, {{"resolution", "24"}}},
      {"teapot-patches", "spline.surface", {{"samples", "512"}}, {{"samples", "8"}}},
      {"bunny", "remesh.isotropic", {{"edge_length_ratio", "0.0005"}}, {{"iterations", "1"}}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.operation);
    Model model{make_sample(c.sample), {}};
    const HalfedgeMesh before = model.mesh;
    const std::string message = error_of([&] { run_op(model, c.operation, c.too_much); });
    EXPECT_NE(message.find(": this would need about "), std::string::npos) << message;
    EXPECT_TRUE(message.find(" MB (") != std::string::npos ||
                message.find(" GB (") != std::string::npos)
        << message;
    EXPECT_NE(message.find("more than the 500 MB left of the test's budget"), std::string::npos)
        << message;
    EXPECT_EQ(model.mesh.positions(), before.positions());
    EXPECT_EQ(model.mesh.n_faces(), before.n_faces());
    EXPECT_EQ(error_of([&] { run_op(model, c.operation, c.fits); }), "(no error)");
  }
  set_memory_budget(saved);
}

// The estimate is of the right size: a run measured by its result is within a factor of three
// of what the model of memory says it needs.
TEST(MemoryBudget, TheMeshEstimateMatchesTheSizeOfAResult) {
  Model model{make_sample("bunny"), {}};
  run_op(model, "subdivide.loop", {{"levels", "3"}});
  const HalfedgeMesh& m = model.mesh;
  const double held = double(m.n_vertices()) * (3 * 8 + 3 * 8 + 4) +  // position, normal, link
                      double(m.n_halfedges()) * 4 * 4 + double(m.n_edges()) * 4 +
                      double(m.n_faces()) * 4;
  const double estimate = mesh_bytes(double(m.n_faces()));
  EXPECT_GT(estimate, held);
  EXPECT_LT(estimate, 3 * held);
}

}  // namespace
}  // namespace polylab
