// Deterministic data parallelism for the kernels: a range cut into chunks of a fixed size, the
// chunks shared out to threads. The chunks do not depend on the thread count, so a body whose
// chunks write disjoint outputs, or whose per-chunk partial results the caller combines in
// chunk order, gives bit-identical results on one thread or sixteen, natively and in wasm.
#pragma once

#include <cstddef>
#include <functional>

#include "core/error.h"

namespace polylab {

/// The threads parallel_for uses: set_thread_count's, else the environment's POLYLAB_THREADS,
/// else the hardware's. Always 1 in a wasm build without pthreads.
size_t thread_count();

/// Sets the thread count (0: back to the default). Tests and benchmarks compare counts.
void set_thread_count(size_t threads);

/// Calls body(begin, end) for the chunks [0, grain), [grain, 2 grain), ... of [0, n), on up to
/// thread_count() threads (the caller's among them), and returns when all have run. With a
/// progress, the calling thread reports the fraction of chunks started between its chunks; a
/// cancel there stops the other threads from starting more, and Cancelled is rethrown after
/// they finish. So is the first exception any chunk throws. A body must not call Progress.
void parallel_for(size_t n, size_t grain, const std::function<void(size_t begin, size_t end)>& body,
                  Progress* progress = nullptr, const char* stage = "");

/// Calls body(begin, end) for the chunks [0, grain), [grain, 2 grain), ... of [0, n) in order,
/// on the calling thread: for a long loop whose steps depend on the ones before. Why chunks at
/// all: a WebAssembly engine moves a function from its baseline code to optimized code only
/// between calls (V8 has no on-stack replacement for wasm), so a loop over millions of
/// elements in one call runs the whole of its first, cold, call in baseline code, about three
/// times slower. A loop body called per chunk through here is a function of its own, and
/// switches after the first chunks.
void serial_chunks(size_t n, size_t grain,
                   const std::function<void(size_t begin, size_t end)>& body);

/// The grain the kernels give serial_chunks: a call per chunk costs nothing beside its work,
/// and a cold run leaves baseline code within the first few chunks.
constexpr size_t kSerialChunk = size_t(1) << 14;

}  // namespace polylab
