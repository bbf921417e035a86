// Queues kept in time order, where items almost always arrive in order: the sim's pending
// samples and the driver's pending control requests.
#pragma once

#include <deque>
#include <iterator>

namespace curtain::sim {

// Inserts `item` after every queued item with a stamp at or before its own, so items with
// equal stamps keep their arrival order and the result depends on the timeline alone.
// Searches from the back: an in-order arrival costs O(1).
template <class T>
void insert_by_time(std::deque<T>& queue, const T& item) {
  auto at = queue.end();
  while (at != queue.begin() && std::prev(at)->time_ns > item.time_ns) --at;
  queue.insert(at, item);
}

}  // namespace curtain::sim
