// A small, portable random number generator. The standard library's distributions differ
// between libstdc++ (native) and libc++ (wasm), so seeded results would differ between the CLI
// and the browser; this one gives the same sequence everywhere.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/geometry/portable_math.h"

namespace polylab {

/// SplitMix64 (Steele, Lea and Flood 2014): fast, full period, good enough for sampling.
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}

  uint64_t next_u64() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return double(next_u64() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n).
  uint64_t below(uint64_t n) { return n ? next_u64() % n : 0; }
  /// Standard normal by the Box–Muller transform.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0;
    while (u <= 0) u = uniform();
    const double v = uniform();
    const double r = std::sqrt(-2.0 * portable_log(u));
    spare_ = r * portable_sin(6.283185307179586 * v);
    has_spare_ = true;
    return r * portable_cos(6.283185307179586 * v);
  }

 private:
  uint64_t state_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace polylab
