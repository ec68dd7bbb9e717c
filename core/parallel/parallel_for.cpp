#include "core/parallel/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#include <thread>
#define POLYLAB_HAS_THREADS 1
#endif

namespace polylab {

namespace {

std::atomic<size_t> chosen_threads{0};

size_t default_threads() {
#ifdef POLYLAB_HAS_THREADS
  if (const char* text = std::getenv("POLYLAB_THREADS")) {
    const long n = std::strtol(text, nullptr, 10);
    if (n > 0) return size_t(std::min(n, 256L));
  }
  return std::max(1u, std::thread::hardware_concurrency());
#else
  return 1;
#endif
}

}  // namespace

size_t thread_count() {
  const size_t chosen = chosen_threads.load(std::memory_order_relaxed);
  static const size_t fallback = default_threads();
#ifdef POLYLAB_HAS_THREADS
  return chosen > 0 ? chosen : fallback;
#else
  (void)chosen;
  return fallback;  // 1: a build without threads runs every chunk on the caller's
#endif
}

void set_thread_count(size_t threads) {
  chosen_threads.store(threads, std::memory_order_relaxed);
}

void parallel_for(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body,
                  Progress* progress, const char* stage) {
  grain = std::max<size_t>(grain, 1);
  const size_t chunks = (n + grain - 1) / grain;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // Claims chunks until none is left; the caller's thread also reports progress.
  auto work = [&](bool caller) {
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) return;
      const size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks) return;
      try {
        if (caller && progress) progress->step(double(c) / double(chunks), stage);
        body(c * grain, std::min(n, (c + 1) * grain));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop.store(true, std::memory_order_relaxed);
        return;
      }
    }
  };
  const size_t threads = std::min(thread_count(), chunks);
#ifdef POLYLAB_HAS_THREADS
  std::vector<std::thread> helpers;
  helpers.reserve(threads > 0 ? threads - 1 : 0);
  for (size_t t = 1; t < threads; ++t) helpers.emplace_back(work, false);
  work(true);
  for (std::thread& t : helpers) t.join();
#else
  (void)threads;
  work(true);
#endif
  if (failure) std::rethrow_exception(failure);
}

}  // namespace polylab
