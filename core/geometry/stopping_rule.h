// When an iterative method stops, decided so that the CLI and the browser stop at the same
// iteration (issue 18): the monitored value (an RMS, an energy) must change by less than a
// relative tolerance for several iterations in a row (converged), or fail to improve on its best
// by that tolerance for a window of iterations (stalled: it oscillates, as ICP's correspondences
// do when they flip between two sets), or the iteration cap is reached. A single change compared
// with a tolerance near rounding, as before, let one ulp decide between stopping at 12 and
// running to 50.
#pragma once

#include <algorithm>
#include <cmath>

namespace polylab {

enum class StopReason { Running, Converged, Stalled, IterationCap };

/// "converged", "stalled", "iteration cap" (the `stopped` figure); "running" before the end.
inline const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::Converged:
      return "converged";
    case StopReason::Stalled:
      return "stalled";
    case StopReason::IterationCap:
      return "iteration cap";
    case StopReason::Running:
      break;
  }
  return "running";
}

struct StoppingParams {
  int max_iterations = 50;  // updates at most
  double tolerance = 1e-6;  // a relative change this small counts as none
  int patience = 3;         // consecutive such changes: converged
  int stall_window = 10;    // updates without improving on the best by the tolerance: stalled
  double exact = 0;         // a value at or below this is converged at once (exact fit)
};

/// Fed the monitored value before each update (the first one at the start); says whether to
/// stop there. Lower is better.
class StoppingRule {
 public:
  explicit StoppingRule(const StoppingParams& params) : p_(params) {}

  StopReason observe(double value) {
    if (values_ > 0) {
      const double scale = std::max(std::abs(previous_), std::abs(value));
      quiet_ = std::abs(previous_ - value) <= p_.tolerance * scale ? quiet_ + 1 : 0;
    }
    if (values_ == 0 || value < best_ - p_.tolerance * std::abs(best_)) {
      best_ = value;
      since_best_ = 0;
    } else {
      ++since_best_;
    }
    previous_ = value;
    ++values_;
    if (value <= p_.exact || quiet_ >= p_.patience) return reason_ = StopReason::Converged;
    if (since_best_ >= p_.stall_window) return reason_ = StopReason::Stalled;
    if (values_ - 1 >= p_.max_iterations) return reason_ = StopReason::IterationCap;
    return StopReason::Running;
  }

  /// Updates made before the stop: the values observed, less the first.
  int iterations() const { return std::max(0, values_ - 1); }
  StopReason reason() const { return reason_; }

 private:
  StoppingParams p_;
  int values_ = 0, quiet_ = 0, since_best_ = 0;
  double previous_ = 0, best_ = 0;
  StopReason reason_ = StopReason::Running;
};

}  // namespace polylab
