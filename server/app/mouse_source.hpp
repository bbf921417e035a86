// The mouse as one more pointer source: pressed, it is a pointer (left button influences,
// right tears); released, it leaves. It goes through the same queue and the same sim code
// as every OSC source, in the slot after the OSC sources' table.
#pragma once

#include <cstdint>

#include "server/app/input_hub.hpp"
#include "config/config.hpp"
#include "input/counters.hpp"

namespace curtain::app {

class MouseSource {
 public:
  explicit MouseSource(std::uint32_t slot) : slot_(slot) {}

  // A button is held at world (x, y) at run time `run_ns` (called once per frame).
  void press(float x, float y, sim::PointerAction action, std::int64_t run_ns, const config::Config& c, InputHub& hub) {
    if (!pressed_) {
      pressed_ = true;
      ++generation_;
      ++appearances_;
      seen_ = true;
    }
    sim::PointerSample s;
    s.source = slot_;
    s.generation = generation_;
    s.time_ns = run_ns;
    s.x = x;
    s.y = y;
    s.strength = c.sim.pointer.force_scale * c.input.mouse_force_scale;
    s.action = action;
    if (!hub.push_mouse(s)) ++dropped_;
  }
  void release(std::int64_t run_ns, InputHub& hub) {
    if (!pressed_) return;
    pressed_ = false;
    sim::PointerSample s;
    s.source = slot_;
    s.generation = generation_;
    s.time_ns = run_ns;
    s.kind = sim::SampleKind::end;
    if (!hub.push_mouse(s)) ++dropped_;
  }

  bool active() const { return pressed_; }
  // Adds the mouse to the sources block of the state file.
  void add_to(input::SourceCounters& c) const {
    const auto m = static_cast<std::size_t>(input::Dialect::mouse);
    if (seen_) {
      ++c.seen;
      ++c.by_dialect[m];
    }
    c.appearances += appearances_;
    c.appearances_by_dialect[m] += appearances_;
    if (pressed_) {
      ++c.active;
      ++c.active_by_dialect[m];
    }
  }

 private:
  std::uint32_t slot_;
  std::uint32_t generation_ = 0;
  bool pressed_ = false;
  bool seen_ = false;
  std::uint64_t appearances_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace curtain::app
