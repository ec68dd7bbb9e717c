#include "core/memory_budget.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "core/error.h"

namespace polylab {

namespace {

// The peak per face of a mesh built from a soup, as subdivision and spline evaluation reach
// it (the benchmarks' resident sizes bear it out within a factor of two).
constexpr double kBytesPerFace = 160;

MemoryBudget& budget() {
  static MemoryBudget b{[] {
                          const long pages = sysconf(_SC_PHYS_PAGES);
                          const long size = sysconf(_SC_PAGE_SIZE);
                          return pages > 0 && size > 0 ? double(pages) * double(size) : INFINITY;
                        },
                        "this machine's memory"};
  return b;
}

}  // namespace

void set_memory_budget(MemoryBudget b) {
  budget() = std::move(b);
}

const MemoryBudget& memory_budget() {
  return budget();
}

double mesh_bytes(double faces) {
  return kBytesPerFace * faces;
}

std::string bytes_text(double bytes) {
  // Binary units, as memory is counted: WebAssembly's 4 GB are 4 x 2^30 bytes.
  char text[32];
  if (bytes >= 0x1p30)
    std::snprintf(text, sizeof text, "%.1f GB", bytes / 0x1p30);
  else
    std::snprintf(text, sizeof text, "%.0f MB", std::ceil(bytes / 0x1p20));
  return text;
}

std::string count_text(double count) {
  std::string digits = std::to_string(int64_t(count));
  for (size_t i = digits.size(); i > 3; i -= 3) digits.insert(i - 3, ",");
  return digits;
}

void check_memory(const std::string& operation, double bytes, const std::string& what,
                  const std::string& advice) {
  const double available = budget().available();
  if (!(bytes > available)) return;
  throw InputError(operation + ": this would need about " + bytes_text(bytes) + " (" + what +
                   "), more than the " + bytes_text(available) + " left of " + budget().limit +
                   "; " + advice);
}

}  // namespace polylab
