// A fixed pool of worker threads for the engine's data-parallel loops.
//
// parallel_for splits [0, n) into one contiguous range per thread. Loops that reduce must
// not depend on that split: the engine reduces over fixed-size chunks in a fixed order, so
// the result has the same bits for any thread count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ovallab {

class ThreadPool {
 public:
  // threads counts the calling thread too; 1 runs everything inline
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }
  // items per thread below which a loop over single grains or pairs runs inline
  static constexpr std::size_t kMinItems = 2048;

  // fn(begin, end) for contiguous ranges covering [0, n); returns when all are done. Runs
  // inline when n < 2 min_per_thread.
  void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn,
                    std::size_t min_per_thread = 1);

  // what the loops did, for tests that must know the work was split: loops run, loops split
  // over the threads, and ranges run by each thread (read between loops only)
  struct Stats {
    std::uint64_t loops = 0, split_loops = 0;
    std::vector<std::uint64_t> ranges_by_thread;
  };
  Stats stats() const;

 private:
  void worker_loop(int index);
  void run_range(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  const std::function<void(std::size_t, std::size_t)>* job_ = nullptr;
  std::size_t job_size_ = 0;
  std::uint64_t loops_ = 0, split_loops_ = 0;  // the caller's
  std::vector<std::uint64_t> ranges_;          // each thread its own entry
};

}  // namespace ovallab
