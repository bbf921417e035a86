#include "curtain/app/frame_times.hpp"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "curtain/util/format.hpp"

namespace curtain::app {

namespace {

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

// "load average 6.3 on 2 cores", or "" when the OS does not say.
std::string load_text() {
  double load[1] = {0.0};
  const unsigned cores = std::thread::hardware_concurrency();
  if (getloadavg(load, 1) != 1) return "";
  return util::format_text("load average %.1f on %u cores", load[0], cores);
}

std::string busy_machine(const std::string& load) {
  return "the machine was busy with other work" + (load.empty() ? std::string() : " (" + load + ")") +
         ": it needs more free cores than it has";
}

}  // namespace

bool FrameTimes::software(const std::string& renderer) {
  for (const char* name : {"llvmpipe", "softpipe", "Software Rasterizer", "SWR", "GDI Generic", "Microsoft Basic"}) {
    if (renderer.find(name) != std::string::npos) return true;
  }
  return false;
}

void FrameTimes::next_frame(std::int64_t interval_ns, std::int64_t dropped_ns, std::int64_t timestep_ns,
                            int max_substeps) {
  intervals_.add(interval_ns);
  if (current_.draw_ns > 0) draws_.add(current_.draw_ns);
  if (dropped_ns > 0) {
    ++drops_;
    explain(current_, interval_ns, timestep_ns, max_substeps);
  }
  current_ = Parts{};
}

void FrameTimes::explain(const Parts& f, std::int64_t interval_ns, std::int64_t timestep_ns, int max_substeps) {
  const std::int64_t budget_ns = max_substeps * timestep_ns;
  const std::int64_t late = std::max<std::int64_t>(f.slept_ns - f.asked_ns, 0);
  const std::int64_t outside = std::max<std::int64_t>(interval_ns - f.step_ns - f.draw_ns - f.slept_ns, 0);
  const std::int64_t most = std::max({f.draw_ns, f.step_ns, late, outside});
  std::string head = util::format_text("a %.3g ms frame, more than the %.3g ms sim.max_substeps catches up",
                                       ms(interval_ns), ms(budget_ns));
  const std::string load = load_text();
  // A stall of the picture, not the sim: more substeps a frame would have caught it up.
  const std::string catch_up = util::format_text(
      "; sim.max_substeps = %lld would catch a stall this long up",
      static_cast<long long>((interval_ns + timestep_ns - 1) / std::max<std::int64_t>(timestep_ns, 1) + 1));
  if (most == f.draw_ns) {
    const bool cpu = software(renderer_);
    why_ = head + util::format_text(": drawing took %.0f ms", ms(f.draw_ns)) +
           (renderer_.empty() ? std::string() : " on " + renderer_) +
           (cpu ? ", a software renderer (the CPU fills every pixel)" + (load.empty() ? "" : ", " + load) +
                      ": this machine needs a GPU, or more free cores"
                : ": the GPU or its driver held the frame") +
           catch_up;
    why_short_ = util::format_text("%.0f ms frame, drawing%s", ms(interval_ns), cpu ? " (software GL)" : "");
  } else if (most == f.step_ns) {
    why_ = head + util::format_text(
                      ": the substeps took %.0f ms: the cloth costs more than this machine has (curtain sweep measures "
                      "it; fewer particles or passes, or a larger sim.timestep_ms)",
                      ms(f.step_ns));
    why_short_ = util::format_text("%.0f ms frame, the sim", ms(interval_ns));
  } else if (most == late) {
    why_ = head +
           util::format_text(": the loop asked to sleep %.1f ms and woke after %.0f ms: ", ms(f.asked_ns),
                             ms(f.slept_ns)) +
           busy_machine(load) + catch_up;
    why_short_ = util::format_text("%.0f ms frame, woke %.0f ms late", ms(interval_ns), ms(late));
  } else {
    why_ = head + util::format_text(": the loop did not run for %.0f ms outside its work and waits: ", ms(outside)) +
           busy_machine(load) + catch_up;
    why_short_ = util::format_text("%.0f ms frame, machine busy", ms(interval_ns));
  }
}

}  // namespace curtain::app
