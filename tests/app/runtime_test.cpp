// The runtime that run and replay share, driven in-process through a scripted frontend:
// live changes never restart sim time, the mouse keeps a slot of its own, --stop-at is a
// sim time, and a replay's window cannot change what it shows.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <tuple>

#include "curtain/app/runtime.hpp"
#include "curtain/config/load.hpp"
#include "curtain/input/osc_encode.hpp"
#include "tests/support/config_with.hpp"
#include "tests/support/image_files.hpp"
#include "tests/support/process.hpp"

namespace curtain::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;

using testing::config_with;

// A frontend whose events the test queues, standing in for a window.
class ScriptedFrontend final : public Frontend {
 public:
  explicit ScriptedFrontend(std::deque<render::WindowEvent>& events) : events_(events) {}
  bool has_window() const override { return true; }
  void poll(std::vector<render::WindowEvent>& out) override {
    out.insert(out.end(), events_.begin(), events_.end());
    events_.clear();
  }
  void draw(const sim::ClothView& view, const render::HudInfo& hud, const render::TuningValues& tuning) override {
    ++draws;
    last_alpha = view.alpha;
    last_hud = hud;
    last_tuning = tuning;
    if (draw_takes.count() > 0) std::this_thread::sleep_for(draw_takes);  // a GPU's work, in wall time
  }
  void apply(const render::RenderDef&) override { ++applies; }
  std::vector<std::string> take_image_problems() override {
    std::vector<std::string> out;
    out.swap(image_problems);
    return out;
  }
  bool paces_frames() const override { return false; }
  bool screenshot(const sim::ClothView&, const std::string&, std::string&) override { return true; }

  int draws = 0;
  int applies = 0;
  std::chrono::nanoseconds draw_takes{0};  // how long each draw takes, at least
  render::HudInfo last_hud;
  render::TuningValues last_tuning;
  float last_alpha = -1.0f;
  std::vector<std::string> image_problems;  // what the window's loader found, for the next poll

 private:
  std::deque<render::WindowEvent>& events_;
};

render::WindowEvent mouse_at(float x, float y) {
  render::WindowEvent e;
  e.kind = render::WindowEvent::Kind::mouse;
  e.x = x;
  e.y = y;
  return e;
}

render::WindowEvent key(render::WindowEvent::Kind kind) {
  render::WindowEvent e;
  e.kind = kind;
  return e;
}

// A /curtain/pointer source `id` at the middle of the world, from 127.0.0.1.
void osc_pointer(Runtime& rt, const std::string& id, std::int64_t run_ns) {
  const input::Bytes bytes = input::OscMessage("/curtain/pointer").string(id).float32(0.5f).float32(0.5f).bytes();
  rt.handoff().decode(bytes.data(), bytes.size(), input::Sender{0x7f000001, 50000, 12345}, run_ns);
}

std::size_t active_in(const sim::Simulation& s, std::size_t slot) {
  return slot < s.pointers().tracks().size() && s.pointers().tracks()[slot].active ? 1 : 0;
}

struct Fixture {
  explicit Fixture(const std::vector<std::string>& sets, Runtime::Mode mode = Runtime::Mode::live)
      : log(util::LogLevel::error), rt(config_with(sets), log, RuntimeHooks{}, std::string{}, mode) {
    auto f = std::make_unique<ScriptedFrontend>(events);
    frontend = f.get();
    rt.attach(std::move(f));
  }
  // One frame at the runtime's own sim time: the frontend's events, then `n` substeps.
  void frame(int n = 1) {
    ASSERT_TRUE(rt.handle_frontend_events(rt.sim().time_ns()));
    for (int i = 0; i < n; ++i) rt.substep();
    rt.end_frame(rt.sim().time_ns(), 0.0, n);
  }
  util::Logger log;
  std::deque<render::WindowEvent> events;
  Runtime rt;
  ScriptedFrontend* frontend = nullptr;
};

TEST(Runtime, ChangingMaxSourcesKeepsSimTimeAndGivesTheMouseTheSlotAfterTheTable) {
  Fixture f({"input.max_sources=4", "sim.sleep=false"});
  osc_pointer(f.rt, "a", 0);
  f.events.push_back(mouse_at(300, 200));
  f.frame(3);
  const sim::Simulation& s = f.rt.sim();
  ASSERT_EQ(s.pointers().tracks().size(), 5u);
  EXPECT_EQ(active_in(s, 4), 1u) << "the mouse is in the slot after the 4 tracked ones";
  EXPECT_EQ(s.pointers().active_count(), 2u);

  const std::int64_t time_before = s.time_ns();
  const std::uint64_t substeps_before = s.counters().substeps;
  ASSERT_EQ(f.rt.controller().apply_setting("input.max_sources", "2"), "");
  EXPECT_EQ(s.time_ns(), time_before) << "a live change must not restart sim time";
  EXPECT_EQ(s.pointers().tracks().size(), 3u);
  EXPECT_EQ(s.pointers().active_count(), 0u) << "every pointer re-enters at its next sample";

  // The held mouse goes on at its new slot, and nothing it sends is rejected.
  f.events.push_back(mouse_at(310, 200));
  f.frame(2);
  EXPECT_EQ(active_in(s, 2), 1u);
  EXPECT_EQ(s.counters().samples_rejected, 0u);
  EXPECT_EQ(s.counters().substeps, substeps_before + 2);
  EXPECT_EQ(s.time_ns(), time_before + 2 * f.rt.config().sim.step.timestep_ns);

  // Grown to 8, the tracked sources fill slots 0..7 and never the mouse's slot 8.
  ASSERT_EQ(f.rt.controller().apply_setting("input.max_sources", "8"), "");
  for (int i = 0; i < 8; ++i) osc_pointer(f.rt, "grown" + std::to_string(i), s.time_ns());
  f.events.push_back(mouse_at(320, 200));
  f.frame(1);
  EXPECT_EQ(active_in(s, 8), 1u);
  EXPECT_EQ(s.pointers().active_count(), 9u) << "8 tracked sources and the mouse, none sharing a slot";
  EXPECT_EQ(s.counters().samples_rejected, 0u);
}

// Adaptive quality in the runtime: a /curtain/quality datagram takes effect at its
// boundary, the clock deals substeps at the level's h, the HUD and the state show the
// level, and adapt() steps down on a measured overload with the request it queued.
TEST(Runtime, AQualityLevelTakesEffectAtItsBoundaryAndShowsInTheHudAndState) {
  Fixture f({"sim.quality=\"adaptive\"", "sim.ladder=[[15, 3], [30, 1, \"approximate\"]]", "sim.sleep=false"});
  f.frame(2);
  EXPECT_EQ(f.frontend->last_hud.quality_level, 0);
  EXPECT_EQ(f.frontend->last_hud.quality_levels, 2);
  const std::int64_t boundary = f.rt.sim().time_ns();
  const input::Bytes bytes = input::OscMessage("/curtain/quality").int32(1).bytes();
  f.rt.handoff().decode(bytes.data(), bytes.size(), input::Sender{0x7f000001, 50000, 12345}, boundary);
  f.frame(1);
  EXPECT_EQ(f.rt.controller().quality_level(), 1);
  EXPECT_EQ(f.rt.sim().def().step.timestep_ns, 30 * kMs);
  EXPECT_EQ(f.rt.sim().def().step.link_solve, sim::LinkSolve::approximate);
  EXPECT_EQ(f.rt.clock().timestep_ns(), 30 * kMs) << "the clock deals substeps at the level's h";
  EXPECT_EQ(f.rt.sim().time_ns(), boundary + 30 * kMs) << "the substep at the boundary already ran at the new h";
  f.frame(1);
  EXPECT_EQ(f.frontend->last_hud.quality_level, 1);
  const RunState state = f.rt.state("run");
  ASSERT_TRUE(state.quality);
  EXPECT_EQ(state.quality->changes, 1);
  EXPECT_NEAR(state.quality->seconds_at_level[0], 0.030, 1e-9);
  EXPECT_NEAR(state.quality->seconds_at_level[1], 0.060, 1e-9);

  // Back to level 0 by hand, then an overload measured by the runtime steps it down.
  const input::Bytes up = input::OscMessage("/curtain/quality").int32(0).bytes();
  f.rt.handoff().decode(up.data(), up.size(), input::Sender{0x7f000001, 50000, 12345}, f.rt.sim().time_ns());
  f.frame(1);
  ASSERT_EQ(f.rt.controller().quality_level(), 0);
  std::optional<input::ControlRequest> change;
  for (int i = 0; i < 100 && !change; ++i) {
    f.frame(1);
    f.rt.substep_cost(20 * kMs);  // each 15 ms substep took 20 ms of wall time
    change = f.rt.adapt(1);
  }
  ASSERT_TRUE(change);
  EXPECT_EQ(change->value, 1);
  EXPECT_NE(change->text.find("over sim.quality_budget"), std::string::npos) << change->text;
  f.frame(1);
  EXPECT_EQ(f.rt.controller().quality_level(), 1) << "applied at the next boundary";
}

// Each reason adapt() gives, as the log and the request's why say it: a backlog with the
// substeps owed and the frame's load, then, at the cheaper level, the level above fitting
// once the dwell has passed. The request is a /curtain/quality from curtain itself.
TEST(Runtime, AdaptSaysWhyItStepsDownForABacklogAndUpWhenTheLevelAboveFits) {
  Fixture f({"sim.quality=\"adaptive\"", "sim.ladder=[[15, 3], [30, 1]]", "sim.quality_dwell_s=1", "sim.sleep=false"});
  f.frame(1);
  f.rt.substep_cost(30 * kMs);  // a 15 ms substep that took 30 ms
  const std::optional<input::ControlRequest> down = f.rt.adapt(5);
  ASSERT_TRUE(down);
  EXPECT_EQ(down->kind, input::ControlRequest::Kind::quality);
  EXPECT_EQ(down->value, 1);
  EXPECT_EQ(down->text, "a frame owed 5 substeps, half of sim.max_substeps or more, taking 2.00 of the wall");
  EXPECT_EQ(down->sender.address, 0x7f000001u);
  EXPECT_EQ(down->time_ns, f.rt.sim().time_ns());
  EXPECT_FALSE(f.rt.adapt(5)) << "decided once: the level waits for its boundary";
  f.frame(1);
  ASSERT_EQ(f.rt.controller().quality_level(), 1);
  std::optional<input::ControlRequest> up;
  for (int i = 0; i < 200 && !up; ++i) {
    f.frame(1);
    f.rt.substep_cost(0);
    up = f.rt.adapt(1);
  }
  ASSERT_TRUE(up);
  EXPECT_EQ(up->value, 0);
  EXPECT_EQ(up->text, "the substeps took 0.00 of the wall over 500 ms: the level above fits");
  const input::Bytes datagram = Runtime::quality_datagram(*up);
  EXPECT_EQ(datagram, input::OscMessage("/curtain/quality").int32(0).string(up->text).bytes());
}

TEST(Runtime, FixedQualityIgnoresALevelAndShowsNone) {
  Fixture f({"sim.sleep=false"});
  const input::Bytes bytes = input::OscMessage("/curtain/quality").int32(1).bytes();
  f.rt.handoff().decode(bytes.data(), bytes.size(), input::Sender{0x7f000001, 50000, 12345}, 0);
  f.frame(2);
  EXPECT_EQ(f.rt.sim().def().step.timestep_ns, 15 * kMs);
  EXPECT_EQ(f.frontend->last_hud.quality_level, -1);
  EXPECT_FALSE(f.rt.state("run").quality);
  EXPECT_FALSE(f.rt.adapt(1000)) << "fixed mode never adapts";
}

TEST(Runtime, StopAtIsASimTimeEvenWhenTheStepChangesOnTheWay) {
  Fixture f({"sim.timestep_ms=15"});
  const std::int64_t stop_ns = 2000 * kMs;
  int substeps = 0;
  while (!f.rt.reached(stop_ns)) {
    if (substeps == 10) {
      ASSERT_EQ(f.rt.controller().apply_setting("sim.timestep_ms", "10"), "");
    }
    f.rt.substep();
    ++substeps;
  }
  // 10 substeps of 15 ms, then ceil(1850 / 10) of 10 ms: the first boundary at or after 2 s.
  EXPECT_EQ(substeps, 10 + 185);
  EXPECT_EQ(f.rt.sim().time_ns(), stop_ns);
  EXPECT_EQ(f.rt.clock().timestep_ns(), 10 * kMs) << "the clock follows the new h";
}

TEST(Runtime, TheWindowsKeysMouseAndPanelActOnTheLiveCloth) {
  const std::string path = curtain::testing::temp_dir("runtime") + "/save.toml";
  std::string saved;
  util::Logger log(util::LogLevel::error);
  std::deque<render::WindowEvent> events;
  Runtime rt(config_with({"sim.sleep=false"}), log, RuntimeHooks{{}, {}, {}, [&](const std::string& p) { saved = p; }},
             path);
  auto frontend = std::make_unique<ScriptedFrontend>(events);
  ScriptedFrontend& screen = *frontend;
  rt.attach(std::move(frontend));

  events.push_back(key(render::WindowEvent::Kind::restart));
  events.push_back(key(render::WindowEvent::Kind::toggle_gravity));
  render::WindowEvent edit = key(render::WindowEvent::Kind::set_value);
  edit.key = "pointer.force_scale";
  edit.value = "0.5";
  events.push_back(edit);
  events.push_back(key(render::WindowEvent::Kind::save_config));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  EXPECT_EQ(rt.controller().counters().resets, 1);
  EXPECT_FALSE(rt.config().sim.step.gravity_enabled);
  EXPECT_FLOAT_EQ(rt.config().sim.pointer.force_scale, 0.5f);
  EXPECT_GE(screen.applies, 1) << "a panel edit reaches the frontend's settings";
  EXPECT_EQ(saved, path);
  EXPECT_NE(config::load(path, {}).config.sim.pointer.force_scale, 1.0f);
  std::remove(path.c_str());

  events.push_back(mouse_at(300, 200));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  rt.substep();
  rt.end_frame(0, 0.0, 1);
  EXPECT_EQ(rt.sim().pointers().active_count(), 1u);
  ASSERT_EQ(screen.draws, 1);
  ASSERT_FALSE(screen.last_hud.active_sources.empty());
  EXPECT_EQ(screen.last_hud.active_sources.back().kind, "mouse");
  EXPECT_EQ(screen.last_hud.active_sources.back().active, 1u);

  events.push_back(key(render::WindowEvent::Kind::quit));
  EXPECT_FALSE(rt.handle_frontend_events(0));
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

render::WindowEvent panel(const std::string& key, const std::string& value) {
  render::WindowEvent e = ::curtain::app::key(render::WindowEvent::Kind::set_value);
  e.key = key;
  e.value = value;
  return e;
}

// 's' writes what the window, the panel or OSC changed in this run, into the site file,
// keeping its comments, its mode, and the --set overrides out of it.
TEST(Runtime, SavingWritesOnlyThisRunsChangesAndKeepsTheFile) {
  const std::string dir = curtain::testing::temp_dir("runtime") + "/site";
  mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/gallery.toml";
  std::ofstream(path) << "# the site's config: do not lose this line\n[pointer]\nforce_scale = 2.0  # gentle\n"
                         "[osc]\nports = [12345]\n";
  chmod(path.c_str(), 0640);
  config::LoadResult loaded = config::load(path, {"osc.ports=[]"});  // a --set for one test run
  ASSERT_TRUE(loaded.ok());
  util::Logger log(util::LogLevel::error);
  std::deque<render::WindowEvent> events;
  std::string saved;
  Runtime rt(loaded.config, log, RuntimeHooks{{}, {}, {}, [&](const std::string& p) { saved = p; }}, path);
  rt.attach(std::make_unique<ScriptedFrontend>(events));
  events.push_back(panel("pointer.influence_radius", "20"));
  events.push_back(key(render::WindowEvent::Kind::toggle_gravity));
  events.push_back(key(render::WindowEvent::Kind::save_config));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  EXPECT_EQ(saved, path);
  const std::string text = file_text(path);
  EXPECT_NE(text.find("# the site's config: do not lose this line"), std::string::npos) << text;
  EXPECT_NE(text.find("force_scale = 2.0  # gentle"), std::string::npos) << text;
  EXPECT_NE(text.find("ports = [12345]"), std::string::npos) << "the --set stays out of the file: " << text;
  EXPECT_NE(text.find("influence_radius = 20.0"), std::string::npos) << text;
  EXPECT_NE(text.find("gravity_enabled = false"), std::string::npos) << text;
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u) << "the file keeps its mode";

  // A read-only site file is left alone, even for root; the changes go next to it.
  chmod(path.c_str(), 0444);
  events.push_back(panel("pointer.tear_radius", "9"));
  events.push_back(key(render::WindowEvent::Kind::save_config));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  EXPECT_EQ(saved, path + ".saved.toml");
  EXPECT_EQ(file_text(path), text);
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0444u);
  EXPECT_NE(file_text(saved).find("tear_radius = 9.0"), std::string::npos) << file_text(saved);
}

// A file a technician is halfway through editing (not TOML at the moment) is never
// overwritten: 's' writes nothing and the log says why and what was not saved.
TEST(Runtime, SavingIntoAFileThatIsNotTomlNowLeavesItAndSaysWhatWasNotSaved) {
  const std::string dir = curtain::testing::temp_dir("runtime") + "/editing";
  mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/gallery.toml";
  std::ofstream(path) << "[pointer]\nforce_scale = 2.0\n";
  config::LoadResult loaded = config::load(path, {"osc.ports=[]"});
  ASSERT_TRUE(loaded.ok());
  const std::string half_edited = "[pointer]\nforce_scale = 2.0\n[render\n";
  std::ofstream(path, std::ios::trunc) << half_edited;
  std::FILE* captured = std::tmpfile();
  util::Logger log(util::LogLevel::info, captured);
  std::deque<render::WindowEvent> events;
  std::string saved;
  Runtime rt(loaded.config, log, RuntimeHooks{{}, {}, {}, [&](const std::string& p) { saved = p; }}, path);
  rt.attach(std::make_unique<ScriptedFrontend>(events));
  events.push_back(panel("pointer.influence_radius", "20"));
  events.push_back(key(render::WindowEvent::Kind::save_config));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  EXPECT_EQ(saved, "") << "nothing was saved";
  EXPECT_EQ(file_text(path), half_edited);
  EXPECT_FALSE(std::ifstream(path + ".saved.toml").good());
  std::rewind(captured);
  std::string said(4096, '\0');
  said.resize(std::fread(said.data(), 1, said.size(), captured));
  std::fclose(captured);
  EXPECT_NE(said.find("config not saved: " + path + " was left as it is, because it is not valid TOML (3:"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("nothing saved (pointer.influence_radius = 20.0)"), std::string::npos) << said;
}

// Without --config the next start reads no file, so 's' writes one of the changes and
// the log says how to load it.
TEST(Runtime, SavingWithoutAConfigFileSaysWhereAndHow) {
  const std::string dir = curtain::testing::temp_dir("runtime") + "/none";
  mkdir(dir.c_str(), 0755);
  char here[4096];
  ASSERT_NE(getcwd(here, sizeof here), nullptr);
  ASSERT_EQ(chdir(dir.c_str()), 0);
  std::FILE* captured = std::tmpfile();
  util::Logger log(util::LogLevel::info, captured);
  std::deque<render::WindowEvent> events;
  Runtime rt(config_with({"osc.ports=[]"}), log, RuntimeHooks{});
  rt.attach(std::make_unique<ScriptedFrontend>(events));
  events.push_back(panel("pointer.force_scale", "0.5"));
  events.push_back(key(render::WindowEvent::Kind::save_config));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  ASSERT_EQ(chdir(here), 0);
  const std::string text = file_text(dir + "/curtain-saved.toml");
  EXPECT_NE(text.find("force_scale = 0.5"), std::string::npos) << text;
  EXPECT_EQ(text.find("ports"), std::string::npos) << "only the change, not the --set: " << text;
  EXPECT_EQ(file_text(dir + "/curtain.toml"), "") << "no ./curtain.toml that nothing would load";
  std::rewind(captured);
  std::string said(4096, '\0');
  said.resize(std::fread(said.data(), 1, said.size(), captured));
  std::fclose(captured);
  EXPECT_NE(said.find("/curtain-saved.toml to use it"), std::string::npos) << said;
  EXPECT_NE(said.find("this run had no --config, so start with --config /"), std::string::npos) << "an absolute path";
}

// At log.level = "debug" the mouse is a source like any other: entering and leaving.
TEST(Runtime, TheMouseEnteringAndLeavingIsLoggedAtDebug) {
  std::FILE* captured = std::tmpfile();
  util::Logger log(util::LogLevel::debug, captured);
  std::deque<render::WindowEvent> events;
  Runtime rt(config_with({}), log, RuntimeHooks{});
  rt.attach(std::make_unique<ScriptedFrontend>(events));
  events.push_back(mouse_at(300, 200));
  events.push_back(mouse_at(305, 200));  // held: no second "entered"
  events.push_back(key(render::WindowEvent::Kind::mouse_up));
  ASSERT_TRUE(rt.handle_frontend_events(0));
  std::rewind(captured);
  std::string said(4096, '\0');
  said.resize(std::fread(said.data(), 1, said.size(), captured));
  std::fclose(captured);
  const auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (std::size_t at = said.find(needle); at != std::string::npos; at = said.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("debug curtain: source entered: mouse"), 1u) << said;
  EXPECT_EQ(count("debug curtain: source left: mouse"), 1u) << said;
}

// A frame longer than sim.max_substeps catches up drops time: the log says so at once with
// what the frame spent it on, then at most once every 10 s of run time with the sum since,
// and at the end what no line told of yet; the HUD and the state file carry the reason.
TEST(Runtime, DroppedTimeIsLoggedWithItsReasonAndRateLimited) {
  std::FILE* captured = std::tmpfile();
  util::Logger log(util::LogLevel::info, captured);
  std::deque<render::WindowEvent> events;
  Runtime rt(config_with({"sim.timestep_ms=10", "sim.max_substeps=5", "osc.ports=[]"}), log, RuntimeHooks{});
  auto owned = std::make_unique<ScriptedFrontend>(events);
  ScriptedFrontend* frontend = owned.get();
  rt.attach(std::move(owned));
  rt.advance(10 * kMs);
  rt.frame_waited(8 * kMs, 300 * kMs);  // asked 8 ms of the OS, woke after 300
  EXPECT_EQ(rt.advance(310 * kMs), 5);
  EXPECT_EQ(rt.clock().dropped_ns(), 260 * kMs);
  rt.end_frame(0, 1.0, 5);
  EXPECT_NE(frontend->last_hud.dropped_why.find("woke 292 ms late"), std::string::npos)
      << frontend->last_hud.dropped_why;
  EXPECT_TRUE(frontend->last_hud.frame_ms_measured);
  EXPECT_EQ(rt.advance(200 * kMs), 5);  // within 10 s of the first line: counted, not logged
  for (int i = 0; i < 200; ++i) rt.advance(50 * kMs);
  rt.frame_waited(0, 0);
  EXPECT_EQ(rt.advance(100 * kMs), 5);  // 10 s later: one line for the two
  EXPECT_EQ(rt.clock().dropped_ns(), 260 * kMs + 150 * kMs + 50 * kMs);
  EXPECT_EQ(rt.advance(100 * kMs), 5);  // right after that line: held back
  rt.log_dropped_since_last_line();     // till the run ends
  rt.log_dropped_since_last_line();     // once
  const RunState state = rt.state("live");
  EXPECT_NE(state.dropped_why.find("a 100 ms frame"), std::string::npos) << state.dropped_why;
  EXPECT_EQ(state.frame_interval.count, 205u);
  std::rewind(captured);
  std::string said(8192, '\0');
  said.resize(std::fread(said.data(), 1, said.size(), captured));
  std::fclose(captured);
  std::size_t lines = 0;
  for (std::size_t at = said.find("dropped "); at != std::string::npos; at = said.find("dropped ", at + 1)) ++lines;
  EXPECT_EQ(lines, 3u) << said;
  EXPECT_NE(said.find("dropped 0.260 s of sim time in 1 frame (0.260 s in all; a replay of this run will not match "
                      "it). The last: a 310 ms frame, more than the 50 ms sim.max_substeps catches up: the loop asked "
                      "to sleep 8.0 ms and woke after 300 ms"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("dropped 0.200 s of sim time in 2 frames (0.460 s in all"), std::string::npos) << said;
  EXPECT_NE(said.find("dropped 0.050 s of sim time in 1 frame (0.510 s in all"), std::string::npos) << said;
}

// The HUD's latency line shows from the first measured sample: one datagram received at
// run time 0 and applied by a substep that ended 4 ms later, summed up a second on.
TEST(Runtime, TheHudShowsTheLatencyOfTheFirstMeasuredSample) {
  Fixture f({"sim.sleep=false"});
  f.rt.end_frame(0, 0.0, 0);  // opens the HUD's one-second window
  EXPECT_FALSE(f.frontend->last_hud.latency_measured);
  const input::Bytes bytes = input::OscMessage("/curtain/pointer").string("a").float32(0.5f).float32(0.5f).bytes();
  f.rt.handoff().decode(bytes.data(), bytes.size(), input::Sender{0x7f000001, 50000, 12345}, 0, 0);
  f.rt.substep();
  f.rt.substep_ended(4 * kMs);
  ASSERT_EQ(f.rt.latency().to_substep().summary().count, 1u);
  f.rt.end_frame(1000 * kMs, 0.0, 1);
  EXPECT_TRUE(f.frontend->last_hud.latency_measured);
  EXPECT_NEAR(f.frontend->last_hud.latency_substep_ms[2], 4.0, 1e-9);
}

// The HUD's rates are over whole seconds of frames: the first second's three frames give
// 3 fps and their mean step time and substeps, which the HUD keeps until the next second
// closes; its counts are the run's.
TEST(Runtime, TheHudAveragesEachSecondOfFramesAndCountsTheRun) {
  Fixture f({"sim.gravity_enabled=false", "sim.sleep=false"});
  osc_pointer(f.rt, "a", 0);
  const input::Bytes junk{0x2f, 0x78, 0x00};
  f.rt.handoff().decode(junk.data(), junk.size(), input::Sender{0x7f000001, 50000, 12345}, 0);
  f.rt.substep();
  f.rt.end_frame(0, 1.0, 1);
  f.rt.end_frame(400 * kMs, 2.0, 2);
  const render::HudInfo& hud = f.frontend->last_hud;
  EXPECT_EQ(hud.fps, 0.0) << "no second closed yet";
  f.rt.end_frame(1000 * kMs, 6.0, 3);
  EXPECT_DOUBLE_EQ(hud.fps, 3.0);
  EXPECT_DOUBLE_EQ(hud.sim_ms_per_frame, 3.0);
  EXPECT_DOUBLE_EQ(hud.substeps_per_frame, 2.0);
  f.rt.end_frame(1500 * kMs, 100.0, 9);
  EXPECT_DOUBLE_EQ(hud.fps, 3.0) << "the open second shows nothing yet";
  EXPECT_DOUBLE_EQ(hud.sim_ms_per_frame, 3.0);
  f.rt.end_frame(2500 * kMs, 0.0, 1);
  EXPECT_DOUBLE_EQ(hud.fps, 2.0 / 1.5) << "two frames over 1.5 s";
  EXPECT_DOUBLE_EQ(hud.sim_ms_per_frame, 50.0);
  EXPECT_DOUBLE_EQ(hud.substeps_per_frame, 5.0);
  EXPECT_DOUBLE_EQ(hud.sim_time_s, static_cast<double>(f.rt.sim().time_ns()) * 1e-9);
  EXPECT_GT(hud.sim_time_s, 0.0);
  EXPECT_EQ(hud.links_total, 80u * 57u + 81u * 56u);
  EXPECT_EQ(hud.links_torn, 0u);
  EXPECT_EQ(hud.osc_datagrams, 2u);
  EXPECT_EQ(hud.osc_malformed, 1u);
  EXPECT_FALSE(hud.gravity);
  EXPECT_FALSE(hud.asleep);
  EXPECT_EQ(hud.quality_level, -1) << "fixed quality shows no level";
  ASSERT_EQ(hud.active_sources.size(), 2u) << "the pointer's dialect, then the mouse";
  EXPECT_EQ(hud.active_sources[0].kind, "pointer");
  EXPECT_EQ(hud.active_sources[0].active, 1u);
  EXPECT_EQ(hud.active_sources[1].kind, "mouse");
  EXPECT_EQ(hud.active_sources[1].active, 0u);
}

// With nothing heard, the raw-input overlay says where curtain listens (or that it
// listens nowhere), and says nothing while it is off (the 'i' key or render.raw_overlay
// turn it on); the panel shows the live settings.
TEST(Runtime, TheRawOverlayNamesWhereItListensAndThePanelShowsTheSettings) {
  Fixture f({"osc.ports=[9000, 9001]", "pointer.force_scale=2", "pointer.influence_radius=20", "pointer.tear_radius=9",
             "tear.distance=60", "sim.iterations=7", "sim.timestep_ms=12.5", "sim.gravity=100"});
  f.frame();
  EXPECT_FALSE(f.frontend->last_hud.input.visible);
  EXPECT_EQ(f.frontend->last_hud.input.no_sources, "");
  f.events.push_back(key(render::WindowEvent::Kind::toggle_raw_overlay));
  f.frame();
  EXPECT_TRUE(f.frontend->last_hud.input.visible);
  EXPECT_EQ(f.frontend->last_hud.input.no_sources, "raw input: no sources heard in the last 2 s on UDP 9000, 9001");
  const render::TuningValues& t = f.frontend->last_tuning;
  EXPECT_EQ(t.force_scale, 2.0f);
  EXPECT_EQ(t.influence_radius, 20.0f);
  EXPECT_EQ(t.tear_radius, 9.0f);
  EXPECT_EQ(t.tear_distance, 60.0f);
  EXPECT_EQ(t.iterations, 7);
  EXPECT_FLOAT_EQ(t.timestep_ms, 12.5f);
  EXPECT_EQ(t.gravity, 100.0f);

  Fixture nowhere({"osc.ports=[]", "render.raw_overlay=true"});
  nowhere.frame();
  EXPECT_EQ(nowhere.frontend->last_hud.input.no_sources,
            "raw input: no sources heard (osc.ports is [], nothing listens)");
}

// The state file's frame_draw_ms is the time the window's draw took, a frame at a time:
// here each draw takes at least 3 ms.
TEST(Runtime, TheStateSaysHowLongEachFramesDrawTook) {
  Fixture f({"osc.ports=[]"});
  f.frontend->draw_takes = std::chrono::milliseconds(3);
  for (int i = 0; i < 4; ++i) {
    f.rt.advance(15 * kMs);  // closes the record of the frame before
    f.frame();
  }
  f.rt.advance(15 * kMs);
  const RunState state = f.rt.state("live");
  EXPECT_EQ(state.frame_draw.count, 4u);
  EXPECT_GE(state.frame_draw.max_ms, 3.0);
  EXPECT_GE(state.frame_draw.p50_ms, 2.9) << "the middle of the histogram bucket that holds 3 ms";
  EXPECT_EQ(f.frontend->draws, 4);
}

// Requests keep the order they arrived in across a frame that drops time: the one drained
// after the drop maps to sim time by the larger dropped total, which must not put it
// before an earlier one still waiting for its boundary and so be undone by it.
TEST(Runtime, RequestsKeepTheirOrderAcrossAFrameThatDropsTime) {
  util::Logger log(util::LogLevel::error);
  Runtime rt(config_with({"sim.timestep_ms=10", "sim.max_substeps=5", "osc.ports=[]"}), log, RuntimeHooks{});
  const input::Sender loopback{0x7f000001, 50000, 12345};
  const auto set_iterations = [&](int k, std::int64_t arrived_ns) {
    const input::Bytes b = input::OscMessage("/curtain/set").string("sim.iterations").int32(k).bytes();
    rt.handoff().decode(b.data(), b.size(), loopback, arrived_ns);
  };
  // A frame as the live loop runs it: the clock deals the substeps, then they run.
  const auto frame = [&](std::int64_t elapsed_ns) {
    const int due = rt.advance(elapsed_ns);
    for (int i = 0; i < due; ++i) rt.substep();
    return due;
  };
  frame(10 * kMs);
  const std::int64_t boundary = rt.sim().time_ns();
  set_iterations(4, boundary + 5 * kMs);   // arrives ahead of the sim, between two boundaries
  frame(10 * kMs);                         // drained: it waits for the boundary after it
  set_iterations(5, boundary + 11 * kMs);  // arrives after it
  EXPECT_EQ(frame(300 * kMs), 5);          // a frame too long: 250 ms dropped before the drain
  EXPECT_EQ(rt.clock().dropped_ns(), 250 * kMs);
  EXPECT_EQ(rt.sim().def().step.iterations, 5) << "the request that arrived last is the one that holds";
}

// A setting checks the images' headers only: a backdrop whose body went bad on disk since
// the start does not refuse it (nor is it decoded for it, on the frame loop's thread);
// what the window's loader then finds is logged once.
TEST(Runtime, ASettingDoesNotDecodeTheImagesAndAnImageProblemIsLoggedOnce) {
  const std::string backdrop = testing::unique_path("runtime", "backdrop.png");
  const testing::Bytes png = testing::png_file({64, 48, 2, 8, false}, [](int x, int, int) { return x; });
  ASSERT_TRUE(testing::write_bytes(backdrop, png));
  std::FILE* captured = std::tmpfile();
  util::Logger log(util::LogLevel::info, captured);
  std::deque<render::WindowEvent> events;
  Runtime rt(config_with({"render.backdrop=\"" + backdrop + "\""}), log, RuntimeHooks{});
  auto owned = std::make_unique<ScriptedFrontend>(events);
  ScriptedFrontend& frontend = *owned;
  rt.attach(std::move(owned));
  ASSERT_TRUE(testing::write_bytes(backdrop, testing::cut(png, png.size() - 20)));  // its header intact
  EXPECT_EQ(rt.controller().apply_setting("render.line_width", "2", "test"), "");
  EXPECT_EQ(frontend.applies, 1);
  const std::string problem = "render.backdrop: cannot read image " + backdrop + ": truncated: it ends inside a chunk";
  frontend.image_problems.push_back(problem);
  for (int frame = 0; frame < 3; ++frame) ASSERT_TRUE(rt.handle_frontend_events(0));
  std::rewind(captured);
  std::string said(8192, '\0');
  said.resize(std::fread(said.data(), 1, said.size(), captured));
  std::fclose(captured);
  std::size_t told = 0;
  for (std::size_t at = said.find(problem); at != std::string::npos; at = said.find(problem, at + 1)) ++told;
  EXPECT_EQ(told, 1u) << said;
  EXPECT_NE(said.find(problem + "; the cloth keeps its last good image"), std::string::npos) << said;
}

// A replay's stamps are its recording's sim times, to the nanosecond and in their own
// order: what is stamped 1 ns after a boundary waits for the next one, what is stamped on
// a boundary is applied there, and a request stamped before one drained earlier is
// applied first (a live run would keep the arrival order instead).
TEST(Runtime, AReplaysStampsAreSimTimesAsTheyAre) {
  Fixture f({"sim.timestep_ms=10", "sim.sleep=false", "osc.ports=[]"}, Runtime::Mode::replay);
  const auto set_iterations = [&](int k, std::int64_t stamp_ns) {
    const input::Bytes b = input::OscMessage("/curtain/set").string("sim.iterations").int32(k).bytes();
    f.rt.handoff().decode(b.data(), b.size(), input::Sender{0x7f000001, 50000, 12345}, stamp_ns);
  };
  const auto iterations = [&] { return f.rt.sim().def().step.iterations; };
  const auto applied = [&] { return f.rt.sim().counters().samples_applied; };
  const int k0 = iterations();
  f.rt.substep();
  f.rt.substep();
  ASSERT_EQ(f.rt.sim().time_ns(), 20 * kMs);
  set_iterations(k0 + 1, 20 * kMs + 1);
  osc_pointer(f.rt, "a", 20 * kMs + 1);
  f.rt.substep();
  EXPECT_EQ(iterations(), k0) << "1 ns after the boundary at 20 ms: not yet";
  EXPECT_EQ(applied(), 0u);
  f.rt.substep();
  EXPECT_EQ(iterations(), k0 + 1) << "at the boundary at 30 ms";
  EXPECT_EQ(applied(), 1u);

  set_iterations(k0 + 2, 40 * kMs);
  osc_pointer(f.rt, "a", 40 * kMs);
  f.rt.substep();
  EXPECT_EQ(iterations(), k0 + 2) << "stamped on the boundary at 40 ms: applied there";
  EXPECT_EQ(applied(), 2u);

  set_iterations(k0 + 3, 70 * kMs);
  set_iterations(k0 + 4, 60 * kMs);  // drained with the one before, stamped earlier
  f.rt.substep();                    // the boundary at 50 ms
  EXPECT_EQ(iterations(), k0 + 2);
  f.rt.substep();
  EXPECT_EQ(iterations(), k0 + 4) << "at 60 ms, though it came second";
  f.rt.substep();
  EXPECT_EQ(iterations(), k0 + 3) << "at 70 ms";
}

TEST(Runtime, AReplaysWindowOnlyShowsIt) {
  Fixture f({"sim.sleep=false"}, Runtime::Mode::replay);
  f.events.push_back(key(render::WindowEvent::Kind::restart));
  f.events.push_back(key(render::WindowEvent::Kind::toggle_gravity));
  f.events.push_back(mouse_at(300, 200));
  render::WindowEvent edit = key(render::WindowEvent::Kind::set_value);
  edit.key = "pointer.force_scale";
  edit.value = "0.5";
  f.events.push_back(edit);
  f.frame(3);
  EXPECT_EQ(f.rt.controller().counters().resets, 0);
  EXPECT_TRUE(f.rt.config().sim.step.gravity_enabled);
  EXPECT_FLOAT_EQ(f.rt.config().sim.pointer.force_scale, 1.0f);
  EXPECT_EQ(f.rt.sim().pointers().active_count(), 0u);
  EXPECT_EQ(f.rt.sim().counters().samples_applied, 0u);

  f.events.push_back(key(render::WindowEvent::Kind::quit));
  EXPECT_FALSE(f.rt.handle_frontend_events(f.rt.sim().time_ns())) << "quit still works";
}

// What the keys say in the default log: live, each key names itself; in a replay's window
// one line says the window only shows, once, and a lone button release says nothing.
TEST(Runtime, TheKeysSayWhatTheyDidAndAReplaysWindowSaysOnceThatItOnlyShows) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> captured(std::tmpfile(), &std::fclose);
  std::string said;
  {
    util::Logger log(util::LogLevel::info, captured.get());
    std::deque<render::WindowEvent> events;
    Runtime live(config_with({"osc.ports=[]"}), log, RuntimeHooks{});
    live.attach(std::make_unique<ScriptedFrontend>(events));
    events.push_back(key(render::WindowEvent::Kind::toggle_gravity));
    events.push_back(key(render::WindowEvent::Kind::toggle_raw_overlay));
    events.push_back(key(render::WindowEvent::Kind::toggle_raw_overlay));
    events.push_back(key(render::WindowEvent::Kind::restart));
    ASSERT_TRUE(live.handle_frontend_events(0));
    EXPECT_FALSE(live.config().sim.step.gravity_enabled);
    EXPECT_EQ(live.controller().counters().resets, 1);

    Runtime replay(config_with({"osc.ports=[]"}), log, RuntimeHooks{}, std::string{}, Runtime::Mode::replay);
    replay.attach(std::make_unique<ScriptedFrontend>(events));
    events.push_back(key(render::WindowEvent::Kind::mouse_up));
    ASSERT_TRUE(replay.handle_frontend_events(0));
    std::fflush(captured.get());
    std::rewind(captured.get());
    said.resize(16384);
    said.resize(std::fread(said.data(), 1, said.size(), captured.get()));
    EXPECT_EQ(said.find("only shows the recording"), std::string::npos) << "a lone release says nothing: " << said;
    events.push_back(key(render::WindowEvent::Kind::restart));
    events.push_back(key(render::WindowEvent::Kind::toggle_gravity));
    ASSERT_TRUE(replay.handle_frontend_events(0));
  }
  std::fflush(captured.get());
  std::rewind(captured.get());
  said.resize(16384);
  said.resize(std::fread(said.data(), 1, said.size(), captured.get()));
  EXPECT_NE(said.find("gravity off ('g' key)"), std::string::npos) << said;
  EXPECT_NE(said.find("raw-input overlay on ('i' key)"), std::string::npos) << said;
  EXPECT_NE(said.find("raw-input overlay off ('i' key)"), std::string::npos) << said;
  EXPECT_NE(said.find("'r' key"), std::string::npos) << said;
  const std::string view_only = "the replay window only shows the recording: keys, mouse and panel do not change it";
  const std::size_t first = said.find(view_only);
  ASSERT_NE(first, std::string::npos) << said;
  EXPECT_EQ(said.find(view_only, first + 1), std::string::npos) << "once: " << said;
}

// Live with render.interpolate, a frame shows the fraction of the next substep the clock is
// into (5 ms of 15); without it, or in a replay, whole substeps (alpha 1).
TEST(Runtime, ALiveFrameInterpolatesByTheClocksLeftoverAndAReplayNever) {
  for (const auto& [mode, interpolate, alpha] :
       {std::tuple{Runtime::Mode::live, true, 1.0f / 3.0f}, std::tuple{Runtime::Mode::live, false, 1.0f},
        std::tuple{Runtime::Mode::replay, true, 1.0f}}) {
    Fixture f({std::string("render.interpolate=") + (interpolate ? "true" : "false"), "osc.ports=[]"}, mode);
    const int due = f.rt.advance(20 * kMs);
    for (int i = 0; i < due; ++i) f.rt.substep();
    ASSERT_EQ(f.rt.clock().leftover_ns(), 5 * kMs);
    f.rt.end_frame(20 * kMs, 0.0, due);
    EXPECT_FLOAT_EQ(f.frontend->last_alpha, alpha) << (mode == Runtime::Mode::live ? "live" : "replay") << interpolate;
  }
}

}  // namespace
}  // namespace curtain::app
