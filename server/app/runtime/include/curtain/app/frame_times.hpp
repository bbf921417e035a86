// Where a window's frames spend their time, and what the machine lacked when time was
// dropped (docs/performance.md, Dropped time in a window). Each frame's interval (from its
// start to the next one's) and its parts: the substeps, the drawing (the GL calls and the
// swap), and the wait before the next frame, as asked of the OS and as it came. When a
// frame took longer than sim.max_substeps substeps, so the next owed more and time was
// dropped, the parts say why: the drawing (a software GL renderer, or a slow GPU), the
// substeps (the cloth costs more than the machine has), or the OS not running the loop
// when it asked to wake (the machine is busy with other work). Measured only: nothing the
// sim does depends on it. The main thread's alone.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "curtain/app/latency.hpp"

namespace curtain::app {

class FrameTimes {
 public:
  // The GL renderer (GL_RENDERER), for the reason: "llvmpipe (LLVM 15.0.6, 256 bits)".
  void set_renderer(std::string renderer) { renderer_ = std::move(renderer); }
  // A software renderer (Mesa's llvmpipe or softpipe, Microsoft's GDI or WARP): the CPU
  // fills every pixel of every frame.
  static bool software(const std::string& renderer);

  // The frame's parts, as they happen.
  void stepped(std::int64_t ns) { current_.step_ns += ns; }
  void drew(std::int64_t ns) { current_.draw_ns += ns; }
  void waited(std::int64_t asked_ns, std::int64_t slept_ns) {
    current_.asked_ns += asked_ns;
    current_.slept_ns += slept_ns;
  }
  // The next frame starts `interval_ns` after the last one did; `dropped_ns` of sim time
  // was dropped in its advance (0 when none) at h = `timestep_ns` and `max_substeps`.
  // Closes the last frame's record.
  void next_frame(std::int64_t interval_ns, std::int64_t dropped_ns, std::int64_t timestep_ns, int max_substeps);

  const LatencyHistogram& intervals() const { return intervals_; }
  const LatencyHistogram& draws() const { return draws_; }
  // What the last frame that dropped time spent its time on, and what the machine lacks
  // ("a 140 ms frame, ...: drawing took 128 ms on llvmpipe, a software renderer ...: this
  // machine needs a GPU, or more free cores; sim.max_substeps = 11 would catch a stall
  // this long up"); "" when none dropped.
  const std::string& why_dropped() const { return why_; }
  // The same in a few words, for the HUD: "140 ms frame, drawing (software GL)".
  const std::string& why_dropped_short() const { return why_short_; }
  // Frames that dropped time.
  std::uint64_t drops() const { return drops_; }

 private:
  struct Parts {
    std::int64_t step_ns = 0, draw_ns = 0, asked_ns = 0, slept_ns = 0;
  };
  void explain(const Parts& frame, std::int64_t interval_ns, std::int64_t timestep_ns, int max_substeps);

  std::string renderer_;
  Parts current_;
  LatencyHistogram intervals_;
  LatencyHistogram draws_;
  std::string why_, why_short_;
  std::uint64_t drops_ = 0;
};

}  // namespace curtain::app
