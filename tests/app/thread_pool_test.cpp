#include <gtest/gtest.h>

#include <atomic>

#include "curtain/app/thread_pool.hpp"
#include "curtain/sim/metrics.hpp"
#include "curtain/sim/simulation.hpp"

namespace curtain::app {
namespace {

TEST(ThreadPool, RunsEveryTaskExactlyOnceManyTimesOver) {
  ThreadPool pool(3);
  std::vector<std::atomic<int>> hits(97);
  for (int round = 0; round < 2000; ++round) {
    const int count = 1 + round % 97;
    auto task = [&](int i) { hits[static_cast<std::size_t>(i)].fetch_add(1); };
    pool.run(count, sim::TaskRef(task));
  }
  int total = 0;
  for (auto& h : hits) total += h.load();
  int expected = 0;
  for (int round = 0; round < 2000; ++round) expected += 1 + round % 97;
  EXPECT_EQ(total, expected);
}

TEST(ThreadPool, ThreadCountNeverChangesTheStateHash) {
  sim::SimDef def;
  def.step.sleep = false;
  def.cloth.columns = 160;
  def.cloth.rows = 120;
  def.world.width = 1400;
  def.world.height = 1000;
  auto run = [&](sim::Executor& exec) {
    sim::Simulation s(def, 4);
    for (int k = 0; k <= 30; ++k) {
      sim::PointerSample p;
      p.time_ns = k * 33'000'000LL;
      p.x = 150.0f + 40.0f * static_cast<float>(k);
      p.y = 300.0f;
      s.push(p);
      p.source = 1;
      p.action = sim::PointerAction::tear;
      p.y = 450.0f;
      p.x = 1300.0f - 40.0f * static_cast<float>(k);
      s.push(p);
    }
    for (int i = 0; i < 80; ++i) s.substep(exec);
    EXPECT_GT(s.counters().tears_total, 0u);
    return sim::state_hash(s.cloth());
  };
  sim::InlineExecutor one;
  ThreadPool two(2), three(3);
  const std::uint64_t h1 = run(one);
  EXPECT_EQ(run(two), h1);
  EXPECT_EQ(run(three), h1);
}

}  // namespace
}  // namespace curtain::app
