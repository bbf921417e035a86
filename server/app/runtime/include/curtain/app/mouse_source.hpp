// The mouse as one more pointer source: pressed, it is a pointer (left button influences,
// right tears); released, it leaves. It goes through the same queue and the same sim code
// as every OSC source, in the slot the hub gives it (the one after the OSC sources' table).
#pragma once

#include <cstdint>

#include "curtain/app/input_handoff.hpp"
#include "curtain/config/config.hpp"
#include "curtain/input/counters.hpp"

namespace curtain::app {

class MouseSource {
 public:
  // A button is held at world (x, y) at run time `run_ns` (called once per frame).
  void press(float x, float y, sim::PointerAction action, std::int64_t run_ns, const config::Config& c,
             InputHandoff& hub) {
    const std::uint32_t slot = hub.mouse_slot();
    if (!pressed_ || slot != slot_) {
      // A new press, or input.max_sources moved the slot (which ended every pointer):
      // either way a new pointer, placed without motion.
      if (!pressed_) ++appearances_;
      pressed_ = true;
      slot_ = slot;
      ++generation_;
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
    hub.push_mouse(s);
  }
  void release(std::int64_t run_ns, InputHandoff& hub) {
    if (!pressed_) return;
    pressed_ = false;
    sim::PointerSample s;
    s.source = slot_;
    s.generation = generation_;
    s.time_ns = run_ns;
    s.kind = sim::SampleKind::end;
    hub.push_mouse(s);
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
  std::uint32_t slot_ = 0;
  std::uint32_t generation_ = 0;
  bool pressed_ = false;
  bool seen_ = false;
  std::uint64_t appearances_ = 0;
};

}  // namespace curtain::app
