// The stopping rule of the iterative methods (core/geometry/stopping_rule.h).
#include "core/geometry/stopping_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace polylab {
namespace {

// Feeds value(0), value(1), ... until the rule stops; returns the updates made.
int run(const StoppingParams& params, const std::function<double(int)>& value, StopReason* why) {
  StoppingRule rule(params);
  for (int i = 0;; ++i)
    if (rule.observe(value(i)) != StopReason::Running) {
      *why = rule.reason();
      return rule.iterations();
    }
}

TEST(StoppingRule, ConvergesAfterSeveralQuietIterationsStallsOnAnOscillationAndHasACap) {
  StoppingParams params;  // tolerance 1e-6, patience 3, window 10, cap 50
  StopReason why;
  // Geometric decay towards 1: changes fall below 1e-6 of the value at i = 20 (0.5^20 < 1e-6).
  EXPECT_EQ(run(
                params, [](int i) { return 1 + std::pow(0.5, i); }, &why),
            22);
  EXPECT_EQ(why, StopReason::Converged);
  // ICP's two-cycle: correspondences flip between two sets whose RMS differ by 1.2e-6.
  auto two_cycle = [](int i) { return i < 5 ? 2.0 - 0.1 * i : (i % 2 ? 1.5 : 1.5 * (1 + 1.2e-6)); };
  EXPECT_EQ(run(params, two_cycle, &why), 15);  // the best (1.5 at i = 5) not beaten by i = 15
  EXPECT_EQ(why, StopReason::Stalled);
  // Steady progress of 1e-4 per iteration runs to the cap.
  EXPECT_EQ(run(
                params, [](int i) { return 1 - 1e-4 * i; }, &why),
            50);
  EXPECT_EQ(why, StopReason::IterationCap);
  // An exact fit stops at once.
  params.exact = 1e-9;
  EXPECT_EQ(run(
                params, [](int i) { return i < 2 ? 1.0 : 0.0; }, &why),
            2);
  EXPECT_EQ(why, StopReason::Converged);
}

// The point of the rule: a value that settles into an oscillation, whether of the last bits or
// of a few correspondences flipping, stops well before the cap whatever its amplitude, so that
// runs whose values differ in their last bits (the CLI's and the browser's) stop alike. The rule
// it replaced, one change against a tolerance of 1e-7, ran to the cap above that amplitude.
TEST(StoppingRule, AnOscillationOfAnyAmplitudeStopsBeforeTheCap) {
  StoppingParams params;
  params.max_iterations = 200;
  for (double amplitude : {1e-15, 1e-12, 1e-9, 1e-7, 3e-7, 1e-6, 3e-6, 1e-5}) {
    SCOPED_TRACE(amplitude);
    for (int phase = 0; phase < 2; ++phase) {
      StopReason why;
      const int updates = run(
          params, [&](int i) { return 1 + std::pow(0.6, i) + amplitude * ((i + phase) % 2); },
          &why);
      EXPECT_NE(why, StopReason::IterationCap);
      EXPECT_LE(updates, 50);  // the decay is below the tolerance by i = 26
    }
  }
}

}  // namespace
}  // namespace polylab
