// The memory an operation may take, and its refusal before it starts (issue 18). Operations
// whose result grows with their parameters (subdivision levels, grid resolutions, samples per
// patch, a target edge length) estimate their peak from them; one that would need more than
// is left is refused with the estimate in the message, so the browser never gets as far as
// running out of its 4 GB half way through, and the CLI not as far as the machine's memory.
#pragma once

#include <functional>
#include <string>

namespace polylab {

struct MemoryBudget {
  std::function<double()> available;  // bytes an operation may still allocate
  std::string limit;                  // what bounds it, for messages ("this machine's memory")
};

/// The budget run by every check_memory: natively the machine's physical memory; the wasm
/// bindings set 4 GB less the heap in use.
void set_memory_budget(MemoryBudget budget);
const MemoryBudget& memory_budget();

/// Peak bytes of a mesh being built with this many faces (triangles or quads, with its
/// vertices, halfedges, positions, normals and the polygon soup it is built from).
double mesh_bytes(double faces);

/// "6.2 GB", "310 MB": bytes for a message.
std::string bytes_text(double bytes);

/// "60,194,816": a count for a message.
std::string count_text(double count);

/// InputError "OPERATION: this would need about 6.2 GB (WHAT), more than the 3.9 GB left of
/// LIMIT; ADVICE" when `bytes` exceed the budget's available memory.
void check_memory(const std::string& operation, double bytes, const std::string& what,
                  const std::string& advice);

}  // namespace polylab
