#include "ovallab/engine/thread_pool.h"

#include <algorithm>
#include <chrono>

namespace ovallab {

namespace {

// A wait on a flag that the other threads set within microseconds. First the processor's pause
// instruction, which notices the flag within a fraction of a microsecond; then
// std::this_thread::yield(), which gives the core away if another thread needs it but is a
// system call (a few microseconds in a virtual machine, twice a step at 8 192 grains).
constexpr auto kPauseFor = std::chrono::microseconds(50);

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// until done(): the pause instruction for kPauseFor, then yields until `until`
template <class Done>
void spin(Done done, std::chrono::steady_clock::time_point until) {
  const auto pause_until = std::chrono::steady_clock::now() + kPauseFor;
  while (!done() && std::chrono::steady_clock::now() < pause_until)
    for (int k = 0; k < 32 && !done(); ++k) cpu_relax();
  while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
}

}  // namespace

ThreadPool::ThreadPool(int threads) : ranges_(static_cast<std::size_t>(std::max(1, threads)), 0) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::run_range(int index) {
  const std::size_t parts = static_cast<std::size_t>(size());
  const std::size_t begin = job_size_ * static_cast<std::size_t>(index) / parts;
  const std::size_t end = job_size_ * static_cast<std::size_t>(index + 1) / parts;
  if (begin < end) {
    (*job_)(begin, end);
    ++ranges_[static_cast<std::size_t>(index)];
  }
}

ThreadPool::Stats ThreadPool::stats() const { return {loops_, split_loops_, ranges_}; }

void ThreadPool::parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn,
                              std::size_t min_per_thread) {
  ++loops_;
  // small loops are cheaper inline than a wake-up of the workers
  if (workers_.empty() || n < 2 * std::max<std::size_t>(1, min_per_thread)) {
    if (n > 0) {
      fn(0, n);
      ++ranges_[0];
    }
    return;
  }
  ++split_loops_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    job_size_ = n;
    pending_.store(static_cast<int>(workers_.size()), std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  run_range(0);
  // the other ranges take about as long as ours
  const auto done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
  spin(done, std::chrono::steady_clock::time_point::max());
}

void ThreadPool::worker_loop(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    // spin a little before sleeping: steps come back to back, a sleep costs a wake-up
    spin([&] { return generation_.load(std::memory_order_acquire) != seen; },
         std::chrono::steady_clock::now() + std::chrono::microseconds(200));
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      seen = generation_.load(std::memory_order_acquire);
      if (stop_.load(std::memory_order_acquire)) return;
    }
    run_range(index);
    pending_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

}  // namespace ovallab
