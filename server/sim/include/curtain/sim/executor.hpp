// How the sim runs work in parallel without owning threads: the app passes an Executor in
// the step context (server/app owns the pool). Every stage splits its work into tasks
// whose results do not depend on how many tasks there are, so the thread count never
// changes the state hash.
#pragma once

#include <type_traits>
#include <utility>

#include "curtain/sim/assert.hpp"

namespace curtain::sim {

// A non-owning callable reference: no allocation on the hot path.
class TaskRef {
 public:
  template <class F>
  TaskRef(F& f) : object_(&f), call_([](void* o, int task) { (*static_cast<F*>(o))(task); }) {}
  void operator()(int task) const { call_(object_, task); }

 private:
  void* object_;
  void (*call_)(void*, int);
};

class Executor {
 public:
  virtual ~Executor() = default;
  // How many tasks run at once; stages split their work into this many parts.
  virtual int concurrency() const = 0;
  // Runs task(0) … task(count-1) and returns when all have finished.
  virtual void run(int count, TaskRef task) = 0;
};

// Runs every task on the calling thread.
class InlineExecutor final : public Executor {
 public:
  int concurrency() const override { return 1; }
  void run(int count, TaskRef task) override {
    for (int i = 0; i < count; ++i) task(i);
  }
};

// The part [begin, end) of [0, total) that task `index` of `parts` owns.
struct Range {
  int begin;
  int end;
};
inline Range split_range(int total, int parts, int index) {
  CURTAIN_ASSERT(total >= 0 && parts >= 1 && index >= 0 && index < parts, "split_range: part index out of range");
  const long long t = total;
  return Range{static_cast<int>(t * index / parts), static_cast<int>(t * (index + 1) / parts)};
}

}  // namespace curtain::sim
