// SimController's requests (/curtain/reset, /gravity, /quality, /set) in process: each
// waits for its boundary, acts, and says in the default log what it did or why it did
// nothing, with the sender.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "curtain/app/sim_controller.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "tests/support/config_with.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

class Controller {
 public:
  explicit Controller(const std::vector<std::string>& sets)
      : captured_(std::tmpfile(), &std::fclose),
        log_(util::LogLevel::info, captured_.get()),
        controller(testing::config_with(sets), log_, {}) {}
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // A request from 10.0.0.5:9000 stamped `time_ns`.
  static input::ControlRequest request(input::ControlRequest::Kind kind, std::int64_t time_ns = 0) {
    input::ControlRequest r;
    r.kind = kind;
    r.time_ns = time_ns;
    r.sender = input::Sender{0x0a000005, 9000, 0};
    return r;
  }
  // What the log said since the last call.
  std::string said() {
    std::fflush(captured_.get());
    std::string text(16384, '\0');
    std::fseek(captured_.get(), static_cast<long>(read_), SEEK_SET);
    text.resize(std::fread(text.data(), 1, text.size(), captured_.get()));
    read_ += text.size();
    std::fseek(captured_.get(), 0, SEEK_END);
    return text;
  }

 private:
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> captured_;  // outlives the logger that writes it
  std::size_t read_ = 0;
  util::Logger log_;

 public:
  SimController controller;
};

using Kind = input::ControlRequest::Kind;

bool says(const std::string& log, const std::string& text) { return log.find(text) != std::string::npos; }

TEST(SimController, ARequestWaitsForItsBoundaryAndThenActsAndIsLogged) {
  Controller c({"sim.sleep=false"});
  input::ControlRequest off = Controller::request(Kind::gravity, 30 * kMs);
  off.value = 0;
  c.controller.push_control(off);
  c.controller.substep();  // the substep at 0
  c.controller.substep();  // at 15 ms
  EXPECT_TRUE(c.controller.config().sim.step.gravity_enabled) << "stamped 30 ms: not yet";
  c.controller.substep();  // at 30 ms: applied first
  EXPECT_FALSE(c.controller.config().sim.step.gravity_enabled);
  EXPECT_TRUE(says(c.said(), "gravity off (/curtain/gravity from 10.0.0.5:9000)"));
  input::ControlRequest on = Controller::request(Kind::gravity, 45 * kMs);
  on.value = 7;
  c.controller.push_control(on);
  c.controller.substep();
  EXPECT_TRUE(c.controller.config().sim.step.gravity_enabled) << "any value but 0 is on";
  EXPECT_TRUE(says(c.said(), "gravity on (/curtain/gravity from 10.0.0.5:9000)"));

  const std::int64_t resets = c.controller.counters().resets;
  c.controller.push_control(Controller::request(Kind::reset, 60 * kMs));
  c.controller.substep();
  EXPECT_EQ(c.controller.counters().resets, resets + 1);
  EXPECT_TRUE(says(c.said(), "/curtain/reset from 10.0.0.5:9000"));
}

TEST(SimController, ASetThatIsTooLongOrWrongIsRejectedAndSaysWhy) {
  Controller c({"sim.sleep=false"});
  input::ControlRequest long_set = Controller::request(Kind::set);
  long_set.key = "sim.iterations";
  long_set.too_long = true;
  c.controller.push_control(long_set);
  input::ControlRequest wrong = Controller::request(Kind::set);
  wrong.key = "sim.iterations";
  wrong.text = "0";
  c.controller.push_control(wrong);
  input::ControlRequest right = Controller::request(Kind::set);
  right.key = "sim.iterations";
  right.text = "5";
  c.controller.push_control(right);
  c.controller.substep();
  EXPECT_EQ(c.controller.counters().settings_rejected, 2);
  EXPECT_EQ(c.controller.counters().settings_applied, 1);
  EXPECT_EQ(c.controller.config().sim.step.iterations, 5);
  const std::string log = c.said();
  EXPECT_TRUE(says(log,
                   "/curtain/set from 10.0.0.5:9000 rejected: 'sim.iterations': a key over 128 bytes or a value "
                   "over 1024 bytes is not read"))
      << log;
  EXPECT_TRUE(says(log, "/curtain/set from 10.0.0.5:9000 rejected: sim.iterations: 0 is out of range [1, 1000]"))
      << log;
  EXPECT_TRUE(says(log, "/curtain/set from 10.0.0.5:9000: sim.iterations: 3 -> 5")) << log;
}

TEST(SimController, AQualityLevelOutsideTheLadderOrInFixedModeIsIgnoredAndSaysWhy) {
  Controller fixed({"sim.sleep=false"});
  input::ControlRequest level = Controller::request(Kind::quality);
  level.value = 1;
  fixed.controller.push_control(level);
  fixed.controller.substep();
  EXPECT_EQ(fixed.controller.quality_level(), 0);
  EXPECT_TRUE(
      says(fixed.said(), "quality level 1 (/curtain/quality from 10.0.0.5:9000) ignored: sim.quality is \"fixed\""));

  Controller adaptive({"sim.quality=\"adaptive\"", "sim.ladder=[[15, 3], [30, 1]]", "sim.sleep=false"});
  for (const int outside : {2, -1}) {
    level.value = outside;
    adaptive.controller.push_control(level);
    adaptive.controller.substep();
    EXPECT_EQ(adaptive.controller.quality_level(), 0);
    EXPECT_TRUE(says(adaptive.said(), "quality level " + std::to_string(outside) +
                                          " (/curtain/quality from 10.0.0.5:9000) ignored: sim.ladder has levels 0..1"))
        << outside;
  }
  level.value = 1;
  level.text = "the bench";
  adaptive.controller.push_control(level);
  adaptive.controller.substep();
  EXPECT_EQ(adaptive.controller.quality_level(), 1);
  EXPECT_EQ(adaptive.controller.quality_counters().changes, 1);
  EXPECT_TRUE(says(adaptive.said(), "(the bench)")) << "the request's own why";
  adaptive.controller.push_control(level);
  adaptive.controller.substep();
  EXPECT_EQ(adaptive.controller.quality_counters().changes, 1) << "the level it runs at already";
  EXPECT_EQ(adaptive.controller.quality_counters().ns_at_level, (std::vector<std::int64_t>{2 * 15 * kMs, 2 * 30 * kMs}))
      << "a level's time counts from the substep whose boundary took it";
}

// A key under config. is the administrator's (where the service writes): never set live.
TEST(SimController, AConfigKeyIsNeverSetLive) {
  Controller c({});
  EXPECT_EQ(c.controller.apply_setting("config.tuned_path", "\"/etc/passwd\""),
            "config.tuned_path is set in the config file or by --set only");
  EXPECT_EQ(c.controller.counters().settings_rejected, 1);
  EXPECT_EQ(c.controller.counters().settings_applied, 0);
}

// A new config logs each changed key with why, says when the grid rebuilt the cloth and
// when the pointer table was resized; a new ladder starts again at level 0.
TEST(SimController, ANewConfigSaysWhatChangedAndANewLadderStartsAtLevelZero) {
  Controller c({"sim.quality=\"adaptive\"", "sim.ladder=[[15, 3], [30, 1]]", "sim.sleep=false"});
  input::ControlRequest level = Controller::request(Kind::quality);
  level.value = 1;
  c.controller.push_control(level);
  c.controller.substep();
  ASSERT_EQ(c.controller.quality_level(), 1);
  c.said();
  c.controller.apply_config(testing::config_with({"sim.quality=\"adaptive\"", "sim.ladder=[[15, 3], [20, 2], [30, 1]]",
                                                  "sim.sleep=false", "cloth.columns=40", "input.max_sources=3"}),
                            "reload");
  EXPECT_EQ(c.controller.quality_level(), 0);
  EXPECT_EQ(c.controller.quality_counters().ns_at_level.size(), 3u);
  EXPECT_EQ(c.controller.sim().cloth().columns(), 40);
  const std::string log = c.said();
  EXPECT_TRUE(says(log, "reload: cloth.columns: 81 -> 40")) << log;
  EXPECT_TRUE(says(log, "cloth rebuilt (reload: the grid changed)")) << log;
  EXPECT_TRUE(says(log, "pointer table resized (reload: input.max_sources = 3)")) << log;
  c.controller.apply_config(c.controller.config(), "again");
  EXPECT_FALSE(says(c.said(), "again")) << "nothing changed, nothing said";
}

// A hand tearing across the middle of the default curtain, 30 Hz samples for 300 ms.
void tear_across(SimController& controller) {
  for (std::int64_t t = 0; t <= 300 * kMs; t += 33 * kMs) {
    sim::PointerSample s;
    s.time_ns = t;
    s.x = 150.0f + static_cast<float>(t / kMs);
    s.y = 150.0f;
    s.action = sim::PointerAction::tear;
    controller.push_sample(s);
  }
}

// The automatic restarts: more than reset.torn_fraction of the links torn, or a torn cloth
// left reset.idle_s with no source; each counted, and logged with the key that did it.
TEST(SimController, ATornClothRestartsByTheTornFractionOrAfterTheIdleTime) {
  Controller torn({"reset.torn_fraction=0.001", "reset.idle_s=0", "sim.sleep=false"});
  tear_across(torn.controller);
  for (int i = 0; i < 25 && torn.controller.counters().auto_resets == 0; ++i) torn.controller.substep();
  EXPECT_EQ(torn.controller.counters().auto_resets, 1);
  EXPECT_EQ(torn.controller.counters().resets, 1);
  EXPECT_TRUE(says(torn.said(), "cloth restarted (reset.torn_fraction)"));

  Controller idle({"reset.torn_fraction=0", "reset.idle_s=0.3", "sim.sleep=false"});
  tear_across(idle.controller);
  for (int i = 0; i < 25; ++i) idle.controller.substep();  // to 360 ms: the hand still there
  ASSERT_GT(idle.controller.sim().links_torn(), 0u);
  EXPECT_EQ(idle.controller.counters().auto_resets, 0) << "the hand is still there";
  int substeps = 0;
  while (idle.controller.counters().auto_resets == 0 && substeps < 200) {
    idle.controller.substep();
    ++substeps;
  }
  EXPECT_EQ(idle.controller.counters().auto_resets, 1);
  EXPECT_EQ(idle.controller.sim().links_torn(), 0u);
  EXPECT_TRUE(says(idle.said(), "cloth restarted (reset.idle_s)"));
  // The pointer times out 500 ms after its last sample (at 297 ms), then 300 ms of idle.
  const std::int64_t restarted_at = idle.controller.sim().time_ns();
  EXPECT_GE(restarted_at, 297 * kMs + 300 * kMs);
  EXPECT_LE(restarted_at, 297 * kMs + 500 * kMs + 300 * kMs + 15 * kMs);
}

}  // namespace
}  // namespace curtain::app
