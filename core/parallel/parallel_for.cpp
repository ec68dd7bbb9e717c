#include "core/parallel/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <system_error>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#include <condition_variable>
#include <thread>
#include <vector>
#define POLYLAB_HAS_THREADS 1
#endif

namespace polylab {

namespace {

std::atomic<size_t> chosen_threads{0};

}  // namespace

size_t thread_count() {
#ifdef POLYLAB_HAS_THREADS
  const size_t chosen = chosen_threads.load(std::memory_order_relaxed);
  if (chosen > 0) return chosen;
  static const size_t fallback = [] {
    if (const char* text = std::getenv("POLYLAB_THREADS")) {
      const long n = std::strtol(text, nullptr, 10);
      if (n > 0) return size_t(std::min(n, 256L));
    }
    return size_t(std::max(1u, std::thread::hardware_concurrency()));
  }();
  return fallback;
#else
  return 1;  // a build without threads runs every chunk on the caller's
#endif
}

void set_thread_count(size_t threads) {
  chosen_threads.store(threads, std::memory_order_relaxed);
}

namespace {

#ifdef POLYLAB_HAS_THREADS
// Helper threads started once and kept: a kernel calls parallel_for hundreds of times (a pass
// per smoothing step), and starting threads for each call cost more than a pass on small meshes.
class Pool {
 public:
  ~Pool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  /// Runs work(false) on `helpers` threads and work(true) on the caller's; returns when all
  /// have returned. One job at a time: false (and nothing run) when another caller has the pool.
  bool run(size_t helpers, const std::function<void(bool)>& work) {
    std::unique_lock<std::mutex> busy(run_mutex_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      try {
        while (threads_.size() < helpers) {
          const size_t id = threads_.size();
          threads_.emplace_back([this, id] { loop(id); });
        }
      } catch (const std::system_error&) {
        // No thread to be had (in wasm, an empty pthread pool): the ones there are do the job,
        // with the same chunks, so the same bits.
      }
      helpers = std::min(helpers, threads_.size());
      job_ = &work;
      wanted_ = helpers;
      checked_in_ = 0;
      ++generation_;
    }
    wake_.notify_all();
    work(true);
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return checked_in_ == wanted_; });
    job_ = nullptr;
    return true;
  }

 private:
  void loop(size_t id) {
    size_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return quit_ || generation_ != seen; });
      if (quit_) return;
      seen = generation_;
      if (id >= wanted_) continue;  // this job wants fewer helpers
      const std::function<void(bool)>* job = job_;
      lock.unlock();
      (*job)(false);
      lock.lock();
      if (++checked_in_ == wanted_) finished_.notify_all();
    }
  }
  std::mutex run_mutex_, mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> threads_;
  const std::function<void(bool)>* job_ = nullptr;
  size_t generation_ = 0, wanted_ = 0, checked_in_ = 0;
  bool quit_ = false;
};

thread_local bool inside_a_chunk = false;  // a nested parallel_for runs on its caller's thread
#endif

}  // namespace

void parallel_for(size_t n, size_t grain, const std::function<void(size_t, size_t)>& body,
                  Progress* progress, const char* stage) {
  grain = std::max<size_t>(grain, 1);
  const size_t chunks = (n + grain - 1) / grain;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  // Claims chunks until none is left; the caller's thread also reports progress.
  const std::function<void(bool)> work = [&](bool caller) {
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) return;
      try {
        // Before claiming: a cancel is seen even when the helpers took every chunk.
        if (caller && progress)
          progress->step(double(std::min(next.load(), chunks)) / double(chunks), stage);
        const size_t c = next.fetch_add(1, std::memory_order_relaxed);
        if (c >= chunks) return;
        body(c * grain, std::min(n, (c + 1) * grain));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        stop.store(true, std::memory_order_relaxed);
        return;
      }
    }
  };
#ifdef POLYLAB_HAS_THREADS
  static Pool pool;
  const size_t threads = std::min(thread_count(), chunks);
  bool ran = false;
  if (threads > 1 && !inside_a_chunk) {
    inside_a_chunk = true;
    ran = pool.run(threads - 1, [&](bool caller) {
      inside_a_chunk = true;
      work(caller);
    });
    inside_a_chunk = false;
  }
  if (!ran) work(true);
#else
  work(true);
#endif
  if (failure) std::rethrow_exception(failure);
}

void serial_chunks(size_t n, size_t grain,
                   const std::function<void(size_t begin, size_t end)>& body) {
  grain = std::max<size_t>(grain, 1);
  for (size_t begin = 0; begin < n; begin += grain) body(begin, std::min(n, begin + grain));
}

}  // namespace polylab
