#include "curtain/app/sweep_scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "curtain/app/replay_session.hpp"
#include "curtain/sim/executor.hpp"

namespace curtain::app {

namespace {

constexpr std::int64_t kSampleRateHz = 30;  // a Kinect bridge's frame rate
constexpr std::int64_t kHandsEnterNs = 200'000'000;
constexpr std::int64_t kHandsLeaveNs = 2'200'000'000;
constexpr std::uint32_t kSweepingHand = 0;
constexpr std::uint32_t kCirclingHand = 1;
constexpr double kYankSpeedPxPerS = 1000.0;
constexpr std::int64_t kYankHoldNs = 300'000'000;

// The cloth's rest rectangle, as sim::Cloth places it (centred in the world, top at
// cloth.top).
struct RestRectangle {
  double left, top, width, height;
};

RestRectangle rest_rectangle(const sim::SimDef& def) {
  const double width = static_cast<double>(def.cloth.columns - 1) * def.cloth.spacing;
  // In the floor pin modes the rows are derived and reach the floor line exactly.
  const double height = sim::pins_on_floor(def.cloth.pin)
                            ? static_cast<double>(sim::floor_line(def.world)) - def.cloth.top
                            : static_cast<double>(def.cloth.rows - 1) * def.cloth.spacing;
  return RestRectangle{def.world.width / 2.0 - width / 2.0, def.cloth.top, width, height};
}

sim::PointerSample hand_sample(std::uint32_t hand, std::int64_t time_ns, double x, double y, float strength) {
  sim::PointerSample s;
  s.source = hand;
  s.time_ns = time_ns;
  s.x = static_cast<float>(x);
  s.y = static_cast<float>(y);
  s.strength = strength;
  s.action = sim::PointerAction::influence;
  s.kind = sim::SampleKind::move;
  return s;
}

class ScriptedScene final : public SweepScene {
 public:
  ScriptedScene(const config::Config& config, const std::vector<sim::PointerSample>& hands) : sim_(config.sim, 2) {
    // The whole timeline is queued up front: the sim applies each sample at the first
    // boundary at or after its stamp, so this equals feeding them as they "arrive", and
    // no input handling falls inside the timed stepping.
    for (const sim::PointerSample& s : hands) sim_.push(s);
  }
  void substep() override { sim_.substep(executor_); }
  const sim::Simulation& sim() const override { return sim_; }
  sim::Simulation& mutable_sim() override { return sim_; }

 private:
  sim::Simulation sim_;
  sim::InlineExecutor executor_;
};

class SessionScene final : public SweepScene {
 public:
  explicit SessionScene(std::unique_ptr<ReplaySession> session) : session_(std::move(session)) {}
  void substep() override { session_->substep(); }
  const sim::Simulation& sim() const override { return session_->controller().sim(); }
  sim::Simulation& mutable_sim() override { return session_->controller().mutable_sim(); }

 private:
  std::unique_ptr<ReplaySession> session_;
};

}  // namespace

config::Config sweep_run_config(const config::Config& base, SweepSetting setting) {
  config::Config c = base;
  c.sim.step.timestep_ns = setting.timestep_ns;
  c.sim.step.iterations = setting.iterations;
  c.sim.step.link_solve = setting.link_solve;
  c.quality.mode = config::QualityDef::Mode::fixed;  // the setting measured, not a ladder's level
  c.sim.step.sleep = false;
  c.reset.idle_s = 0.0;
  c.reset.torn_fraction = 0.0;
  c.sim.step.threads = 1;
  return c;
}

std::vector<sim::PointerSample> scripted_hands(const sim::SimDef& def, std::int64_t duration_ns) {
  const RestRectangle cloth = rest_rectangle(def);
  const double centre_x = cloth.left + cloth.width / 2.0;
  const double sweep_y = cloth.top + 0.45 * cloth.height;
  const double sweep_amplitude = 0.4 * cloth.width;
  const double circle_y = cloth.top + 0.75 * cloth.height;
  const double circle_radius = 0.15 * cloth.width;
  const double pi = std::numbers::pi;
  const float strength = def.pointer.force_scale;

  std::vector<sim::PointerSample> out;
  for (std::int64_t cycle = 0; cycle * kScriptCycleNs <= duration_ns; ++cycle) {
    const std::int64_t cycle_start = cycle * kScriptCycleNs;
    for (std::int64_t i = 0;; ++i) {
      // Exact integer stamps (no accumulated rounding): i/30 s after the hands enter.
      const std::int64_t since_enter = i * 1'000'000'000 / kSampleRateHz;
      const std::int64_t t = cycle_start + kHandsEnterNs + since_enter;
      if (t > cycle_start + kHandsLeaveNs || t > duration_ns) break;
      const double s = static_cast<double>(since_enter) * 1e-9;
      out.push_back(hand_sample(kSweepingHand, t, centre_x - sweep_amplitude * std::cos(pi * s), sweep_y, strength));
      // Starts at the circle's left point and turns clockwise on screen (y is down).
      out.push_back(hand_sample(kCirclingHand, t, centre_x - circle_radius * std::cos(2.0 * pi * s),
                                circle_y - circle_radius * std::sin(2.0 * pi * s), strength));
    }
    const std::int64_t leave = cycle_start + kHandsLeaveNs;
    if (leave <= duration_ns) {
      for (std::uint32_t hand : {kSweepingHand, kCirclingHand}) {
        sim::PointerSample end;
        end.source = hand;
        end.time_ns = leave;
        end.kind = sim::SampleKind::end;
        out.push_back(end);
      }
    }
  }
  return out;
}

namespace {
// One hand's straight move from (x0, y0) to (x1, y1) at `speed` px/s, sampled at 30 Hz from
// `start_ns`; returns when it arrives.
std::int64_t straight_move(std::vector<sim::PointerSample>& out, std::uint32_t hand, std::int64_t start_ns, double x0,
                           double y0, double x1, double y1, double speed, float strength) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const std::int64_t duration_ns = std::llround(length / speed * 1e9);
  for (std::int64_t i = 0;; ++i) {
    const std::int64_t since = i * 1'000'000'000 / kSampleRateHz;
    const double f =
        std::min(1.0, static_cast<double>(since) / static_cast<double>(std::max<std::int64_t>(1, duration_ns)));
    out.push_back(
        hand_sample(hand, start_ns + std::min(since, duration_ns), x0 + (x1 - x0) * f, y0 + (y1 - y0) * f, strength));
    if (since >= duration_ns) break;
  }
  return start_ns + duration_ns;
}
}  // namespace

std::vector<sim::PointerSample> scripted_tearing_hands(const sim::SimDef& def, std::int64_t duration_ns) {
  const RestRectangle cloth = rest_rectangle(def);
  const double floor_y = std::min<double>(sim::floor_line(def.world), cloth.top + 2.0 * cloth.height);
  const float strength = def.pointer.force_scale;
  const double centre_x = cloth.left + cloth.width / 2.0;
  std::vector<sim::PointerSample> out;
  for (std::int64_t cycle = 0; cycle * kScriptCycleNs <= duration_ns; ++cycle) {
    const std::int64_t start = cycle * kScriptCycleNs + kHandsEnterNs;
    // Hand 0 grabs the middle and yanks it down to the floor; hand 1 swipes across low.
    const std::int64_t end0 = straight_move(out, kSweepingHand, start, centre_x, cloth.top + 0.4 * cloth.height,
                                            centre_x, floor_y, kYankSpeedPxPerS, strength);
    const std::int64_t end1 =
        straight_move(out, kCirclingHand, start, cloth.left + 0.1 * cloth.width, cloth.top + 0.8 * cloth.height,
                      cloth.left + 0.9 * cloth.width, cloth.top + 0.8 * cloth.height, kYankSpeedPxPerS, strength);
    for (auto [hand, end] : {std::pair{kSweepingHand, end0}, std::pair{kCirclingHand, end1}}) {
      sim::PointerSample s;
      s.source = hand;
      s.time_ns = end + kYankHoldNs;
      s.kind = sim::SampleKind::end;
      out.push_back(s);
    }
  }
  std::erase_if(out, [&](const sim::PointerSample& s) { return s.time_ns > duration_ns; });
  std::stable_sort(out.begin(), out.end(),
                   [](const sim::PointerSample& a, const sim::PointerSample& b) { return a.time_ns < b.time_ns; });
  return out;
}

std::unique_ptr<SweepScene> make_scripted_scene(const config::Config& config,
                                                const std::vector<sim::PointerSample>& hands) {
  return std::make_unique<ScriptedScene>(config, hands);
}

std::unique_ptr<SweepScene> open_session_scene(const std::string& path, const config::Config& config, util::Logger& log,
                                               std::string& error) {
  std::unique_ptr<ReplaySession> session = ReplaySession::open(path, config, log, error);
  if (!session) return nullptr;
  return std::make_unique<SessionScene>(std::move(session));
}

}  // namespace curtain::app
