// The sim's Executor for more than one thread. A run() returns only after every worker
// has acknowledged it, so the job's parameters never change under a late worker. Workers
// spin briefly between the many short fork-joins of a substep (about 15 per substep), then
// sleep on a futex (called directly: the kernel checks the value atomically, so no
// wake-up is ever lost), so an idle curtain costs no CPU.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "curtain/sim/executor.hpp"

namespace curtain::app {

class ThreadPool final : public sim::Executor {
 public:
  // `threads` counts the calling thread: ThreadPool(2) starts one worker.
  explicit ThreadPool(int threads);
  ~ThreadPool() override;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int concurrency() const override { return static_cast<int>(workers_.size()) + 1; }
  void run(int count, sim::TaskRef task) override;

 private:
  void work_loop(std::uint32_t seen);
  void drain();
  void wake_workers();

  std::vector<std::thread> workers_;
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // 32-bit: waited on with a plain futex
  alignas(64) std::atomic<int> next_{0};
  alignas(64) std::atomic<int> finished_{0};
  // The current job; written only while no worker is inside it.
  int count_ = 0;
  const sim::TaskRef* task_ = nullptr;
  std::atomic<bool> stop_{false};
  std::atomic<int> sleepers_{0};  // workers in futex_wait, so run() skips the wake syscall when none
};

}  // namespace curtain::app
