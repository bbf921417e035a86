// The scene every run of `curtain sweep` simulates: the config's cloth, left alone
// (settle: no samples at all), driven by a built-in scripted pair of hands, or by a
// recorded session, with only h and K changed between runs.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/sim/pointer.hpp"
#include "curtain/sim/simulation.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::app {

// One point of the sweep: the substep length h and the relaxation passes K.
struct SweepSetting {
  std::int64_t timestep_ns = 0;
  int iterations = 0;
  sim::LinkSolve link_solve = sim::LinkSolve::exact;  // the third axis (--link-solves)
};

// The config of one run: `base` with h, K and the link solve replaced, and everything that
// would make runs incomparable or their timing noisy turned off: sleeping (a cloth that
// sleeps stops costing anything, at a moment that depends on h), the auto-reset rules (a
// restart in one run and not in another would swamp the error), threads (cost is one
// core's) and adaptive quality (it would run a ladder's level instead).
config::Config sweep_run_config(const config::Config& base, SweepSetting setting);

// The built-in input, sampled at 30 Hz like a Kinect bridge and placed relative to the
// cloth's rest rectangle (so it fits any grid). It repeats every kScriptCycleNs:
//   0.0-0.2 s  nobody: the cloth sags under gravity (pure PBD stretch, K-dependent);
//   0.2-2.2 s  hand 0 sweeps across 80% of the width at 45% of the height and back
//              (x = centre - 0.4 W cos(pi t / 1 s), peak 0.4 W pi/s, 500 px/s on the
//              default curtain), pushing a fold across the cloth; hand 1 circles the
//              lower part (centre at 75% height, radius 0.15 W, one turn per second:
//              0.3 W pi/s, 380 px/s), stirring and stretching the hem;
//   2.2-3.0 s  both hands leave and the cloth swings free (numerical damping shows).
// Both hands only influence; neither tears, and the default curtain does not tear at the
// reference settings. Even so, runs at different h end far apart: the influence test is
// inside/outside the radius, so which particles a hand catches depends on h and the
// trajectories part (docs/performance.md). That is why settle is the default scene.
inline constexpr std::int64_t kScriptCycleNs = 3'000'000'000;
std::vector<sim::PointerSample> scripted_hands(const sim::SimDef& def, std::int64_t duration_ns);

// The tearing scene (--scene tear, and the tear test of every --ladder level): visitors who
// pull hard, twice as fast as the hands scene's. Every kScriptCycleNs, 0.2 s in, hand 0
// grabs the middle of the cloth (40% of its height) and yanks it straight down to the floor
// line (or to twice the cloth's height, if nearer) at 1000 px/s, while hand 1 swipes across
// 80% of the width at 80% of the height at the same speed; each holds 0.3 s where it
// stopped, then leaves. At the reference settings the default curtain stretches (strain
// under 1) but does not tear; at a large h or a small K the links the hands drag reach
// tear.distance and break, so the scene shows which settings tear more easily.
std::vector<sim::PointerSample> scripted_tearing_hands(const sim::SimDef& def, std::int64_t duration_ns);

// One run's simulation, advanced one substep at a time.
class SweepScene {
 public:
  virtual ~SweepScene() = default;
  virtual void substep() = 0;
  virtual const sim::Simulation& sim() const = 0;
  // For restarting the run from another run's state (sweep --horizon).
  virtual sim::Simulation& mutable_sim() = 0;
};

// The scripted hands on a fresh sim::Simulation, stepped inline (one thread).
std::unique_ptr<SweepScene> make_scripted_scene(const config::Config& config,
                                                const std::vector<sim::PointerSample>& hands);

// A recording replayed exactly as `curtain replay` does (ReplaySession). Returns nullptr
// with `error` set when the file cannot be read.
std::unique_ptr<SweepScene> open_session_scene(const std::string& path, const config::Config& config, util::Logger& log,
                                               std::string& error);

}  // namespace curtain::app
