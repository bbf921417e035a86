#include "calibrate_command.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "curtain/app/frontend.hpp"
#include "curtain/app/output_files.hpp"
#include "curtain/app/packet_source.hpp"
#include "curtain/app/startup.hpp"
#include "curtain/config/save.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/input/calibrator.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/util/format.hpp"
#include "curtain/util/line_writer.hpp"
#include "curtain/util/logger.hpp"
#include "curtain/util/safe_write.hpp"
#include "curtain/util/seconds.hpp"
#include "curtain/util/signals.hpp"

namespace curtain::app {

namespace {

const char* corner_name(std::size_t index, std::size_t count) {
  if (count != 4) return "";
  static const char* const kNames[] = {" (top left)", " (top right)", " (bottom right)", " (bottom left)"};
  return kNames[index];
}

// Which mapping the command calibrates: a built-in dialect, or a [custom.<name>] table.
struct Target {
  input::Dialect dialect = input::Dialect::pointer;
  std::int16_t custom = -1;
  std::string key_prefix;  // "mapping.kinectv2." or "custom.<name>."
};

std::optional<Target> resolve(const std::string& name, const config::Config& cfg) {
  for (const input::Dialect d : input::kOscDialects) {
    if (name == input::dialect_name(d)) return Target{d, -1, "mapping." + name + "."};
  }
  if (name.rfind("custom.", 0) == 0) {
    for (std::size_t i = 0; i < cfg.input.custom.size(); ++i) {
      if (cfg.input.custom[i].name == name.substr(7)) {
        return Target{input::Dialect::custom, static_cast<std::int16_t>(i), name + "."};
      }
    }
  }
  return std::nullopt;
}

// Raw hand samples of the calibrated mapping into the calibrator; everything else the
// decoder does (samples, controls) goes nowhere. Guarded by the caller's lock.
class CalibrationFeed final : public input::SourceSink, public input::ControlSink, public input::ObservationListener {
 public:
  CalibrationFeed(const Target& target, input::Calibrator& calibrator, const input::MappingDef& ranges,
                  const input::TrackerContext& context, util::Logger& log)
      : target_(target), calibrator_(calibrator), ranges_(ranges), context_(context), log_(log) {
    ranges_.transform.clear();
  }
  bool sample(const sim::PointerSample&) override { return true; }
  void source_event(const input::SourceEvent&) override {}
  void control(const input::ControlRequest&) override {}

  void observed(const input::ObservationReport& r) override {
    const input::Observation& o = r.observation;
    if (o.dialect != target_.dialect || o.custom != target_.custom) return;
    if (r.verdict == input::Verdict::invalid) return;  // a lost joint's zeros, NaN
    ++samples_;
    const std::string hand = input::format_ipv4(o.sender.address) + ":" + std::to_string(o.sender.port) + ":" +
                             std::string(o.user) + ":" + std::string(o.joint);
    last_ns_ = o.time_ns;
    if (const auto at = input::map_to_world(ranges_, context_, o.x, o.y))
      remember_hand(hand, {at->x, at->y}, o.time_ns);
    const std::size_t target = calibrator_.current();
    if (calibrator_.observe(hand, o.x, o.y, o.time_ns)) {
      const input::PointPair& p = calibrator_.pairs().back();
      log_.info(util::format_text("target %zu of %zu taken: raw (%.4g, %.4g) from %s", target + 1,
                                  calibrator_.targets().size(), p.from.x, p.from.y, hand.c_str()));
    }
  }

  std::uint64_t samples() const { return samples_; }
  std::int64_t last_ns() const { return last_ns_; }
  // Hands heard within the last half second, world px under the ranges.
  std::vector<std::array<float, 2>> hands(std::int64_t now_ns) const {
    std::vector<std::array<float, 2>> out;
    for (const Hand& h : hands_) {
      if (now_ns - h.time_ns < 500'000'000) out.push_back(h.at);
    }
    return out;
  }

 private:
  struct Hand {
    std::string key;
    std::array<float, 2> at;
    std::int64_t time_ns;
  };
  void remember_hand(const std::string& key, std::array<float, 2> at, std::int64_t t) {
    for (Hand& h : hands_) {
      if (h.key == key) {
        h.at = at;
        h.time_ns = t;
        return;
      }
    }
    if (hands_.size() < 16) hands_.push_back(Hand{key, at, t});
  }

  Target target_;
  input::Calibrator& calibrator_;
  input::MappingDef ranges_;
  input::TrackerContext context_;
  util::Logger& log_;
  std::uint64_t samples_ = 0;
  std::int64_t last_ns_ = 0;
  std::vector<Hand> hands_;
};

// One line on stdout that cannot hold calibrate up: a pipe nobody reads gets a second,
// then the line is dropped (the log has the result too).
void print_line(const std::string& line) {
  util::LineWriter out(STDOUT_FILENO);
  out.line(line);
  out.finish(std::chrono::steady_clock::now() + std::chrono::seconds(1));
}

std::string transform_text(const input::Homography& h) {
  config::Value v = std::vector<double>(h.begin(), h.end());
  return config::format_value(v);
}

// "2026-12-20 17:50 UTC", now.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &utc);
  return text;
}

std::string joined(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

// The transform with a note saying what it is, when and how well it was fitted, and the
// keys it replaces (the ranges and mirror) turned into comments.
config::TextEdits calibration_edits(const Target& target, const std::string& dialect, const std::string& residual,
                                    const std::string& transform) {
  const std::string date = utc_now();
  config::TextEdits e;
  e.set = {{target.key_prefix + "transform", transform}};
  e.note_marker = "curtain calibrate";
  e.note = "curtain calibrate --dialect " + dialect + ", " + date + ": " + residual;
  for (const char* replaced : {"x_min", "x_max", "y_min", "y_max", "mirror"}) {
    e.comment_out.push_back(target.key_prefix + replaced);
  }
  e.comment_out_note = "replaced by transform (curtain calibrate, " + date + ")";
  return e;
}

// Which of the replaced keys were turned into comments, and which could not be.
void report_commented(const config::SaveResult& saved, util::Logger& log) {
  if (!saved.commented_out.empty()) {
    log.info("commented out " + joined(saved.commented_out) + " in " + saved.path +
             ": the transform replaces them (their lines stay, to restore by hand)");
  }
  if (!saved.left.empty()) {
    log.warn("left " + joined(saved.left) + " in " + saved.path +
             " as they are (an inline table takes no comments); the transform replaces them all the same");
  }
}

// The decoder and the calibrator it feeds, behind a packet source: live, the network
// thread hands the datagrams over while the main thread draws, so both go through `mutex`.
class Calibration final : public PacketSink {
 public:
  Calibration(const config::Config& cfg, const Target& target, const CalibrateOptions& o, util::Logger& log)
      : options_(o),
        log_(log),
        calibrator_(input::calibration_targets(cfg.sim.world.width, cfg.sim.world.height, o.points == 9 ? 3 : 2),
                    settings(cfg, target, o)),
        feed_(target, calibrator_, mapping(cfg, target), tracker_context(cfg), log),
        decoder_(enabled_input(cfg, target), tracker_context(cfg), feed_, feed_) {
    decoder_.set_listener(&feed_);
  }

  void packet(const Packet& p) override {
    std::lock_guard lock(mutex);
    decoder_.decode(p.data, p.size, p.from, p.stamp_ns);
  }
  void tick(std::int64_t now_ns) override {
    std::lock_guard lock(mutex);
    decoder_.expire(now_ns);
  }

  // Says which target to hold when it changed since the last call. Under `mutex`.
  void tell_progress() {
    if (calibrator_.done() || calibrator_.current() == told_) return;
    told_ = calibrator_.current();
    const input::PlanePoint& t = calibrator_.targets()[told_];
    log_.info(util::format_text("target %zu of %zu: hold one %s hand still for %.3g s at (%.0f, %.0f) px%s", told_ + 1,
                                calibrator_.targets().size(), options_.dialect.c_str(), options_.hold_s, t.x, t.y,
                                corner_name(told_, calibrator_.targets().size())));
  }
  // What the window shows at `now_ns`. Under `mutex`.
  render::CalibrationScreen screen(std::int64_t now_ns) const {
    render::CalibrationScreen screen;
    screen.active = true;
    for (const auto& t : calibrator_.targets())
      screen.targets.push_back({static_cast<float>(t.x), static_cast<float>(t.y)});
    screen.taken = calibrator_.taken();
    screen.progress = static_cast<float>(calibrator_.progress());
    screen.hands = feed_.hands(now_ns);
    screen.message = util::format_text("hold one hand still on target %zu of %zu for %.3g s", calibrator_.current() + 1,
                                       calibrator_.targets().size(), options_.hold_s);
    return screen;
  }

  const input::Calibrator& calibrator() const { return calibrator_; }
  std::uint64_t samples() const { return feed_.samples(); }
  std::mutex mutex;  // the decoder, the feed and the calibrator

 private:
  static const input::MappingDef& mapping(const config::Config& cfg, const Target& t) {
    return t.custom >= 0 ? cfg.input.custom[static_cast<std::size_t>(t.custom)].mapping
                         : cfg.input.mappings[static_cast<std::size_t>(t.dialect)];
  }
  // The still radius in raw units, through the ranges' scale (a still hand's jitter is a
  // few px of the picture whatever the bridge's unit).
  static input::CalibratorSettings settings(const config::Config& cfg, const Target& t, const CalibrateOptions& o) {
    const input::MappingDef& m = mapping(cfg, t);
    const double raw_per_px =
        std::min(std::abs(m.x_max - m.x_min) / cfg.sim.world.width, std::abs(m.y_max - m.y_min) / cfg.sim.world.height);
    input::CalibratorSettings s;
    s.hold_ns = util::seconds_to_ns(o.hold_s);
    s.still_radius = o.still_px * raw_per_px;
    return s;
  }
  // A mapping switched off (enabled = false, e.g. until it is calibrated) still hears its
  // hands here; nothing it decodes reaches a cloth.
  static input::InputDef enabled_input(const config::Config& cfg, const Target& t) {
    input::InputDef def = cfg.input;
    (t.custom >= 0 ? def.custom[static_cast<std::size_t>(t.custom)].mapping
                   : def.mappings[static_cast<std::size_t>(t.dialect)])
        .enabled = true;
    return def;
  }

  const CalibrateOptions& options_;
  util::Logger& log_;
  input::Calibrator calibrator_;
  CalibrationFeed feed_;
  input::OscDecoder decoder_;
  std::size_t told_ = static_cast<std::size_t>(-1);
};

// Bad usage or a config the command cannot work with: exit 2, with the reason logged.
bool usable(const CalibrateOptions& o, const std::optional<Target>& target, util::Logger& log) {
  if (!target) {
    std::string names;
    for (const input::Dialect d : input::kOscDialects) {
      names += std::string(names.empty() ? "" : ", ") + input::dialect_name(d);
    }
    log.error("calibrate: --dialect " + config::echo(o.dialect) + " is not a dialect; one of " + names +
              ", or custom.<name> for a [custom.<name>] table of the config");
    return false;
  }
  if (o.out_path.empty() && o.config_path.empty()) {
    log.error("calibrate: say where the transform goes: --out F.toml, or --config F to edit that file in place");
    return false;
  }
  if (!o.out_path.empty() && !o.config_path.empty() && util::same_file(o.out_path, o.config_path)) {
    log.error("calibrate: --out names the --config file (" + o.out_path +
              "); leave --out out to edit --config in place, or give --out a file of its own");
    return false;
  }
  if (const std::string clash = clashing_files({{"--config", o.config_path, o.out_path.empty()},
                                                {"--out", o.out_path, true},
                                                {"--session", o.session},
                                                {"--screenshot", o.screenshot, true}});
      !clash.empty()) {
    log.error("calibrate: " + clash);
    return false;
  }
  if (o.points != 4 && o.points != 9) {
    log.error("calibrate: --points is 4 (the corners) or 9 (a 3 x 3 grid)");
    return false;
  }
  if (!(o.still_px > 0.0) || !std::isfinite(o.still_px) || !(o.hold_s > 0.0) || !(o.timeout_s > 0.0) ||
      !(o.hold_s <= util::kMaxSeconds) || !(o.timeout_s <= util::kMaxSeconds)) {
    log.error("calibrate: --still-px, --hold-s and --timeout-s must be positive and finite, the times at most 1e9 s");
    return false;
  }
  return true;
}

enum class Ending { done, stopped, timed_out, ran_out };

// From a recording, as fast as it reads, in 100 ms slices of its time.
Ending calibrate_recorded(Calibration& c, RecordedPackets& packets, const CalibrateOptions& o,
                          util::SignalWatch& signals) {
  constexpr std::int64_t kSliceNs = 100'000'000;
  const std::int64_t give_up = util::seconds_to_ns(o.timeout_s);
  for (std::int64_t t = 0;; t = util::saturating_add(t, kSliceNs)) {
    packets.deliver_until(std::min(t, give_up));
    std::lock_guard lock(c.mutex);
    if (c.calibrator().done()) return Ending::done;
    c.tell_progress();
    if (signals.stop_requested()) return Ending::stopped;
    if (t >= give_up) return Ending::timed_out;
    if (packets.exhausted()) return Ending::ran_out;
  }
}

// Live: the network thread feeds it while this thread draws the targets (or not, headless)
// every 16 ms, until it is done, --timeout-s passes, or a stop or the window's quit.
Ending calibrate_live(Calibration& c, Frontend* frontend, const config::Config& cfg, const CalibrateOptions& o,
                      util::SignalWatch& signals, std::int64_t origin, util::Logger& log) {
  std::int64_t next_silence_note = 5'000'000'000;
  const std::int64_t give_up = util::seconds_to_ns(o.timeout_s);
  std::vector<render::WindowEvent> events;
  sim::ClothView empty_view;
  empty_view.world_width = cfg.sim.world.width;
  empty_view.world_height = cfg.sim.world.height;
  for (;;) {
    const std::int64_t now = steady_ns() - origin;
    render::HudInfo hud;
    {
      std::lock_guard lock(c.mutex);
      if (c.calibrator().done()) return Ending::done;
      c.tell_progress();
      if (now >= next_silence_note && c.samples() == 0) {
        log.warn("calibrate: no " + o.dialect + " hand heard yet; check the bridge sends to this machine's " +
                 "osc.ports (`curtain monitor` shows what arrives)");
        next_silence_note = now + 10'000'000'000;
      }
      hud.input.calibration = c.screen(now);
    }
    if (signals.stop_requested()) return Ending::stopped;
    if (now >= give_up) return Ending::timed_out;
    if (frontend) {
      events.clear();
      frontend->poll(events);
      for (const auto& e : events) {
        if (e.kind == render::WindowEvent::Kind::quit) return Ending::stopped;
      }
      frontend->draw(empty_view, hud, render::TuningValues{});
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(16));
  }
}

// The live run around calibrate_live: the window (unless --headless), the sockets, and the
// screenshot at the end.
Ending calibrate_listening(Calibration& c, const config::Config& cfg, const Target& target, const CalibrateOptions& o,
                           std::vector<render::DecodedImage>& images, util::SignalWatch& signals, util::Logger& log) {
  std::unique_ptr<Frontend> frontend =
      o.headless ? nullptr
                 : open_frontend(cfg, true, "calibrating headless: the log says which target to hold", log, images);
  images.clear();
  if (frontend && !frontend->has_window()) frontend.reset();
  const std::int64_t origin = steady_ns();
  LivePackets packets(cfg.input.osc, origin, log);
  std::string error;
  if (!packets.start(c, error)) {
    log.error("calibrate: " + error + ", so no hand can be heard");
    return Ending::ran_out;
  }
  log.info("calibrating " + target.key_prefix + "transform: " + std::to_string(c.calibrator().targets().size()) +
           " targets, inset 10 % from the world box's corners; --timeout-s " + util::format_text("%g", o.timeout_s));
  const Ending ending = calibrate_live(c, frontend.get(), cfg, o, signals, origin, log);
  packets.stop();
  if (frontend && !o.screenshot.empty()) {
    sim::ClothView empty_view;
    empty_view.world_width = cfg.sim.world.width;
    empty_view.world_height = cfg.sim.world.height;
    if (!frontend->screenshot(empty_view, o.screenshot, error)) log.warn("calibrate: screenshot: " + error);
  }
  return ending;
}

// The fit, written into the file: exit 0 written, 1 no fit or not written.
int write_fit(const input::Calibrator& calibrator, const Target& target, const CalibrateOptions& o, Ending ending,
              util::Logger& log) {
  if (ending != Ending::done) {
    log.error(util::format_text("calibrate: no fit: %zu of %zu targets taken (%s)", calibrator.taken(),
                                calibrator.targets().size(),
                                ending == Ending::stopped   ? "stopped"
                                : !o.session.empty()        ? "the recording ended or passed --timeout-s"
                                : ending == Ending::ran_out ? "no OSC port could be bound"
                                                            : "--timeout-s passed"));
    return 1;
  }
  const std::optional<input::HomographyFit> fit = calibrator.fit();
  if (!fit) {
    log.error(
        "calibrate: the points taken do not pin a transform down (three of them on a line, or taken out of the "
        "targets' order?); run it again");
    return 1;
  }
  const std::string key = target.key_prefix + "transform";
  const std::string text = transform_text(fit->h);
  const std::string residual = util::format_text(
      "%zu points, residual %.2f px RMS, %.2f px at worst%s", calibrator.pairs().size(), fit->rms_px, fit->max_px,
      calibrator.pairs().size() == 4 ? " (four points fit exactly; --points 9 measures the error)" : "");
  log.info("fit from " + residual);
  const std::string write_to = !o.out_path.empty() ? o.out_path : o.config_path;
  const config::SaveResult saved = config::save_edits(write_to, calibration_edits(target, o.dialect, residual, text));
  if (!saved.ok) {
    log.error("calibrate: " + saved.error);
    print_line(key + " = " + text);
    return 1;
  }
  log.info("wrote " + key + " to " + saved.path + (saved.path != write_to ? " (" + write_to + " is read-only)" : ""));
  report_commented(saved, log);
  print_line(key + " = " + text);
  return 0;
}

}  // namespace

int run_calibrate(const CalibrateOptions& o, util::Logger& log, util::SignalWatch& signals) {
  std::vector<render::DecodedImage> images;
  const std::optional<config::Config> loaded = load_config(o.config_path, o.sets, log, o.headless ? nullptr : &images);
  if (!loaded) return 2;
  const config::Config& cfg = *loaded;
  const std::optional<Target> target = resolve(o.dialect, cfg);
  if (!usable(o, target, log)) return 2;
  Calibration calibration(cfg, *target, o, log);
  Ending ending = Ending::ran_out;
  if (!o.session.empty()) {
    std::string error;
    std::unique_ptr<RecordedPackets> packets =
        RecordedPackets::open(o.session, cfg, log, error, ReplayPorts{true, std::nullopt});
    if (!packets || !packets->start(calibration, error)) {
      log.error("calibrate: " + error);
      return 2;
    }
    log.info("calibrating " + target->key_prefix + "transform from " + o.session);
    ending = calibrate_recorded(calibration, *packets, o, signals);
  } else {
    ending = calibrate_listening(calibration, cfg, *target, o, images, signals, log);
  }
  return write_fit(calibration.calibrator(), *target, o, ending, log);
}

}  // namespace curtain::app
