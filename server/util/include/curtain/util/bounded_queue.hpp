// A bounded multi-producer, single-consumer queue. The network thread (and the window,
// for the mouse) push; the sim thread drains once per substep boundary. Bounded so a
// flood cannot grow memory: a full queue refuses, and the producer counts the loss.
#pragma once

#include <cstddef>
#include <deque>
#include <mutex>
#include <vector>

namespace curtain::util {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {}

  // False (and nothing queued) when full.
  bool push(T value) {
    std::lock_guard lock(mutex_);
    if (items_.size() >= capacity_) return false;
    items_.push_back(std::move(value));
    return true;
  }
  // Moves everything queued into `out` (appends), in push order.
  void drain(std::vector<T>& out) {
    std::lock_guard lock(mutex_);
    out.insert(out.end(), std::make_move_iterator(items_.begin()), std::make_move_iterator(items_.end()));
    items_.clear();
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return items_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::deque<T> items_;
  std::size_t capacity_;
};

}  // namespace curtain::util
