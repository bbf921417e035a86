#include "curtain/app/thread_pool.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <climits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define CURTAIN_PAUSE() _mm_pause()
#else
#define CURTAIN_PAUSE() std::this_thread::yield()
#endif

namespace curtain::app {

namespace {
// About 50 µs of spinning: longer than the gap between two fork-joins of a substep,
// far shorter than the gap between frames.
constexpr int kSpins = 20000;
// After this many pauses a waiting thread yields instead: when the machine has more
// runnable threads than cores, the thread it waits for may need this core to finish.
constexpr int kSpinsBeforeYield = 2000;

// Sleeps while *word == expected (checked atomically by the kernel).
void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, expected, nullptr, nullptr, 0);
}
void futex_wake_all(std::atomic<std::uint32_t>& word) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}
}  // namespace

void ThreadPool::wake_workers() {
  if (sleepers_.load(std::memory_order_seq_cst) > 0) futex_wake_all(generation_);
}

ThreadPool::ThreadPool(int threads) {
  // Workers start from generation 0 as it is now: a worker that reads the generation
  // itself could start after the first run() bumped it and miss that run.
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work_loop(0); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true);
  generation_.fetch_add(1, std::memory_order_seq_cst);
  futex_wake_all(generation_);
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::drain() {
  for (int i = next_.fetch_add(1, std::memory_order_acq_rel); i < count_;
       i = next_.fetch_add(1, std::memory_order_acq_rel)) {
    (*task_)(i);
  }
}

void ThreadPool::work_loop(std::uint32_t seen) {
  for (;;) {
    for (int spins = 0; generation_.load(std::memory_order_acquire) == seen && spins < kSpins; ++spins) {
      if (spins < kSpinsBeforeYield) {
        CURTAIN_PAUSE();
      } else {
        std::this_thread::yield();
      }
    }
    while (generation_.load(std::memory_order_seq_cst) == seen) {
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      futex_wait(generation_, seen);
      sleepers_.fetch_sub(1, std::memory_order_seq_cst);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_acquire)) return;
    drain();
    finished_.fetch_add(1, std::memory_order_acq_rel);
  }
}

void ThreadPool::run(int count, sim::TaskRef task) {
  if (workers_.empty() || count <= 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  task_ = &task;
  count_ = count;
  next_.store(0, std::memory_order_relaxed);
  finished_.store(0, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_seq_cst);  // publishes the job
  wake_workers();
  drain();
  const int workers = static_cast<int>(workers_.size());
  for (int spins = 0; finished_.load(std::memory_order_acquire) < workers; ++spins) {
    if (spins < kSpinsBeforeYield) {
      CURTAIN_PAUSE();
    } else {
      std::this_thread::yield();
    }
  }
}

}  // namespace curtain::app
