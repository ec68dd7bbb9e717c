// parallel_for: every index once, whatever the thread count; failures and cancels come back to
// the caller; and the kernels that use it give bit-identical results on 1, 2 and 3 threads.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "core/parallel/parallel_for.h"
#include "core/samples/samples.h"
#include "test_util.h"

using namespace polylab;

namespace {

// Restores the default thread count when a test ends.
struct Threads {
  explicit Threads(size_t n) { set_thread_count(n); }
  ~Threads() { set_thread_count(0); }
};

TEST(Parallel, EveryIndexRunsOnceInChunksThatDoNotDependOnTheThreads) {
  for (size_t threads : {1, 2, 3, 7})
    for (size_t n : {0, 1, 99, 100, 101, 100000}) {
      const Threads use(threads);
      std::vector<std::atomic<int>> seen(n);
      std::mutex mutex;
      std::set<std::pair<size_t, size_t>> chunks;
      parallel_for(n, 100, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
        const std::lock_guard<std::mutex> lock(mutex);
        chunks.insert({begin, end});
      });
      for (size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << i << " of " << n;
      ASSERT_EQ(chunks.size(), (n + 99) / 100);
      for (const auto& [begin, end] : chunks) {
        EXPECT_EQ(begin % 100, 0u);
        EXPECT_EQ(end, std::min(n, begin + 100));
      }
    }
}

TEST(Parallel, SerialChunksRunInOrderOnTheCallersThread) {
  const Threads use(3);
  for (size_t n : {0, 1, 99, 100, 101, 1000}) {
    std::vector<std::pair<size_t, size_t>> chunks;
    serial_chunks(n, 100, [&](size_t begin, size_t end) { chunks.push_back({begin, end}); });
    ASSERT_EQ(chunks.size(), (n + 99) / 100) << n;
    for (size_t c = 0; c < chunks.size(); ++c)
      EXPECT_EQ(chunks[c], std::make_pair(100 * c, std::min(n, 100 * c + 100))) << n;
  }
  const std::thread::id caller = std::this_thread::get_id();
  std::set<std::thread::id> ids;
  serial_chunks(64, 1, [&](size_t, size_t) { ids.insert(std::this_thread::get_id()); });
  EXPECT_EQ(ids, std::set<std::thread::id>{caller});
  EXPECT_EQ(error_of([] {
              serial_chunks(1000, 10, [](size_t begin, size_t) {
                if (begin == 500) throw InputError("chunk 50 failed");
              });
            }),
            "chunk 50 failed");
}

TEST(Parallel, UsesTheThreadsItIsGiven) {
  const Threads use(2);
  std::mutex mutex;
  std::set<std::thread::id> ids;
  parallel_for(64, 1, [&](size_t, size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::lock_guard<std::mutex> lock(mutex);
    ids.insert(std::this_thread::get_id());
  });
  EXPECT_EQ(ids.size(), 2u);
}

TEST(Parallel, AFailureOrACancelReachesTheCaller) {
  const Threads use(3);
  EXPECT_EQ(error_of([] {
              parallel_for(1000, 10, [](size_t begin, size_t) {
                if (begin == 500) throw InputError("chunk 50 failed");
              });
            }),
            "chunk 50 failed");
  Progress progress;
  progress.cancel();
  std::atomic<size_t> ran{0};
  auto slow = [&](size_t, size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ran.fetch_add(1);
  };
  EXPECT_THROW(parallel_for(1000, 10, slow, &progress, "x"), Cancelled);
  EXPECT_LT(ran.load(), 20u);  // the others stop claiming chunks
  // Chunks too quick for the caller to claim one: the cancel is still seen.
  EXPECT_THROW(parallel_for(
                   4, 1, [](size_t, size_t) {}, &progress, "x"),
               Cancelled);
}

TEST(Parallel, KernelsGiveTheSameBitsOnOneTwoAndThreeThreads) {
  auto run = [](size_t threads, const char* sample, const char* op,
                const std::vector<std::pair<std::string, std::string>>& params) {
    const Threads use(threads);
    Model model{make_sample(sample), {}};
    if (std::string(sample) == "noisy-bunny") run_op(model, "subdivide.loop", {{"levels", "2"}});
    // 2.9k points: past RBF's global fit, so the local fits and their blend run.
    if (std::string(op) == "recon.rbf")
      run_op(model, "points.downsample", {{"voxel_ratio", "0.02"}});
    run_op(model, op, params);
    std::vector<double> out;
    for (const Vec3& p : model.mesh.positions()) out.insert(out.end(), {p.x(), p.y(), p.z()});
    if (auto n = model.mesh.get_vertex_property<Vec3>("v:normal"))
      for (const Vec3& v : n.vector()) out.insert(out.end(), {v.x(), v.y(), v.z()});
    for (const std::string& name : model.mesh.vertex_property_names())
      if (auto f = model.mesh.get_vertex_property<double>(name))
        out.insert(out.end(), f.vector().begin(), f.vector().end());
    return out;
  };
  const std::vector<std::pair<std::string, std::string>> taubin = {{"iterations", "5"}},
                                                         cotangent = {{"weights", "cotangent"}};
  for (auto [sample, op, params] :
       {std::tuple{"noisy-bunny", "smooth.taubin", taubin},
        std::tuple{"noisy-bunny", "smooth.laplacian", cotangent},
        std::tuple{"noisy-bunny", "curvature.principal",
                   std::vector<std::pair<std::string, std::string>>{}},
        std::tuple{"scan-bunny", "points.normals",
                   std::vector<std::pair<std::string, std::string>>{}},
        // 59k faces: past distance tracking, so the batched loop ranks edges in chunks.
        std::tuple{"noisy-bunny", "simplify.qem",
                   std::vector<std::pair<std::string, std::string>>{{"target_ratio", "0.1"}}},
        std::tuple{"noisy-bunny", "remesh.isotropic",
                   std::vector<std::pair<std::string, std::string>>{{"iterations", "2"}}},
        std::tuple{"points-torus", "recon.rbf",
                   std::vector<std::pair<std::string, std::string>>{{"resolution", "24"}}},
        std::tuple{"bunny", "iso.marching_cubes",
                   std::vector<std::pair<std::string, std::string>>{{"field", "gyroid"},
                                                                    {"resolution", "40"}}}}) {
    const std::vector<double> one = run(1, sample, op, params);
    EXPECT_EQ(run(2, sample, op, params), one) << op;
    EXPECT_EQ(run(3, sample, op, params), one) << op;
  }
}

}  // namespace
