// polylab_bench [FILTER]: runs the cases whose name contains FILTER; prints one JSON object per
// case: {"case", "ms" (median), "min_ms", "items", "unit", "cold": bool, "figures": {...}}.
// polylab_bench --cold CASE: in this fresh process, prepares CASE's inputs and times its first
// run only: {"case", "cold_ms"}.
#include <cstring>
#include <map>

#include "bench.h"

#ifdef __EMSCRIPTEN__
#include <emscripten/heap.h>
#else
#include <sys/resource.h>
#endif
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace polylab::bench {

std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}

namespace {
std::map<std::string, double>* current_figures = nullptr;
}

double memory_mb() {
#ifdef __EMSCRIPTEN__
  return double(emscripten_get_heap_size()) / (1 << 20);
#else
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024;
#endif
}

void report_figure(const std::string& key, double value) {
  if (current_figures) (*current_figures)[key] = value;
}

}  // namespace polylab::bench

int main(int argc, char** argv) {
  using namespace polylab::bench;
#ifdef __GLIBC__
  // Freed memory stays in the process for the next allocations, as a wasm module keeps the
  // memory it grew. Otherwise glibc hands every large block back to the system on free and maps
  // fresh zero pages for the next one: each native repeat paid a page fault per 4 kB that the
  // wasm repeats do not, on some virtual machines more than the work itself. Cold runs still
  // pay for their first touch, in both. (The CLI keeps glibc's default, which holds less memory
  // at its peak.)
  mallopt(M_MMAP_MAX, 0);         // large blocks from the heap, not from fresh mappings
  mallopt(M_TRIM_THRESHOLD, -1);  // and the heap never handed back
#endif
  if (argc == 3 && std::strcmp(argv[1], "--write") == 0) return write_inputs(argv[2]);
  if (argc == 3 && std::strcmp(argv[1], "--cold") == 0) {
    for (const Case& c : registry()) {
      if (c.name != argv[2] || !(c.prepare || c.setup)) continue;
      if (c.prepare) c.prepare();
      if (c.setup) c.setup();
      const double t0 = now_ms();
      c.run();
      std::printf("{\"case\":\"%s\",\"cold_ms\":%.3f}\n", c.name.c_str(), now_ms() - t0);
      return 0;
    }
    return 1;
  }
  const char* filter = argc > 1 ? argv[1] : "";
  for (const Case& c : registry()) {
    if (std::strstr(c.name.c_str(), filter) == nullptr) continue;
    std::vector<double> times;
    double items = 0;
    std::map<std::string, double> figures;
    current_figures = &figures;
    if (c.prepare) c.prepare();
    for (int r = 0; r < c.repeats; ++r) {
      if (c.setup) c.setup();
      const double t0 = now_ms();
      items = c.run();
      times.push_back(now_ms() - t0);
    }
    if (c.check) c.check();
    current_figures = nullptr;
    std::sort(times.begin(), times.end());
    std::printf(
        "{\"case\":\"%s\",\"ms\":%.3f,\"min_ms\":%.3f,\"items\":%.0f,\"unit\":\"%s\",\"cold\":%s,"
        "\"figures\":{",
        c.name.c_str(), times[times.size() / 2], times.front(), items, c.items_unit.c_str(),
        (c.prepare || c.setup) && c.cold ? "true" : "false");
    bool first = true;
    for (const auto& [k, v] : figures) {
      std::printf("%s\"%s\":%.9g", first ? "" : ",", k.c_str(), v);
      first = false;
    }
    std::printf("}}\n");
    std::fflush(stdout);
  }
  return 0;
}
