// A tiny benchmark harness shared by the native and the wasm build of polylab_bench: each case
// runs a few times and reports its median time as one JSON line, so scripts/bench.mjs can put
// native and wasm figures side by side.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace polylab::bench {

struct Case {
  std::string name;
  std::string items_unit;       // what `items` counts ("triangles", "points", ...)
  std::function<double()> run;  // one repetition; returns the number of items processed
  int repeats = 5;
  /// Run once after the timed repetitions, untimed: measures the last result (errors, counts)
  /// and reports them with report_figure().
  std::function<void()> check = nullptr;
  /// Run before each repetition, untimed: prepares the input (a fresh copy to modify).
  std::function<void()> setup = nullptr;
  /// Run once before anything is timed: builds the inputs. Cases that have it also report a
  /// cold time (the first run in a fresh process, as a user meets it) with --cold; so do cases
  /// with a setup (which then builds the inputs).
  std::function<void()> prepare = nullptr;
  /// Whether --cold measures the case (with a prepare or a setup); off where a first run
  /// teaches nothing the fixed-size cases do not, and would rebuild large inputs.
  bool cold = true;
};

std::vector<Case>& registry();

struct Registrar {
  explicit Registrar(Case c) { registry().push_back(std::move(c)); }
  /// With the inputs `prepare` builds (so that the case also reports a cold time).
  Registrar(Case c, std::function<void()> prepare) {
    c.prepare = std::move(prepare);
    registry().push_back(std::move(c));
  }
};

/// Milliseconds since an arbitrary start.
inline double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

/// Extra figures a case wants reported with its time (errors, iterations, ...).
void report_figure(const std::string& key, double value);

/// Writes the benchmark inputs that other tools load (the browser benchmark, the npm peers)
/// into a folder.
int write_inputs(const std::string& folder);

/// The million points of the hull case (in a ball) and of the Delaunay case (in a square), as
/// raw little-endian doubles (x y z ... and x y ...).
void write_ball_points(const std::string& path);
void write_square_points(const std::string& path);
/// Writes `count` doubles as raw little-endian bytes.
void write_raw_doubles(const std::string& path, const double* values, size_t count);

/// Megabytes the process holds: the wasm heap, or the native peak resident set.
double memory_mb();

}  // namespace polylab::bench
