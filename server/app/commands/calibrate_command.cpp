#include "calibrate_command.hpp"

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <thread>

#include "curtain/app/frontend.hpp"
#include "curtain/app/output_files.hpp"
#include "curtain/app/startup.hpp"
#include "curtain/config/save.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/input/calibrator.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/input/udp_listener.hpp"
#include "curtain/pcap/pcap_file.hpp"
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

}  // namespace

int run_calibrate(const CalibrateOptions& o, util::Logger& log, util::SignalWatch& signals) {
  std::vector<render::DecodedImage> images;
  const std::optional<config::Config> loaded = load_config(o.config_path, o.sets, log, o.headless ? nullptr : &images);
  if (!loaded) return 2;
  const config::Config& cfg = *loaded;
  const std::optional<Target> target = resolve(o.dialect, cfg);
  if (!target) {
    std::string names;
    for (const input::Dialect d : input::kOscDialects)
      names += std::string(names.empty() ? "" : ", ") + input::dialect_name(d);
    log.error("calibrate: --dialect " + config::echo(o.dialect) + " is not a dialect; one of " + names +
              ", or custom.<name> for a [custom.<name>] table of the config");
    return 2;
  }
  const std::string write_to = !o.out_path.empty() ? o.out_path : o.config_path;
  if (write_to.empty()) {
    log.error("calibrate: say where the transform goes: --out F.toml, or --config F to edit that file in place");
    return 2;
  }
  if (!o.out_path.empty() && !o.config_path.empty() && util::same_file(o.out_path, o.config_path)) {
    log.error("calibrate: --out names the --config file (" + o.out_path +
              "); leave --out out to edit --config in place, or give --out a file of its own");
    return 2;
  }
  if (const std::string clash = clashing_files({{"--config", o.config_path, o.out_path.empty()},
                                                {"--out", o.out_path, true},
                                                {"--session", o.session},
                                                {"--screenshot", o.screenshot, true}});
      !clash.empty()) {
    log.error("calibrate: " + clash);
    return 2;
  }
  if (o.points != 4 && o.points != 9) {
    log.error("calibrate: --points is 4 (the corners) or 9 (a 3 x 3 grid)");
    return 2;
  }
  if (!(o.still_px > 0.0) || !std::isfinite(o.still_px) || !(o.hold_s > 0.0) || !(o.timeout_s > 0.0) ||
      !(o.hold_s <= util::kMaxSeconds) || !(o.timeout_s <= util::kMaxSeconds)) {
    log.error("calibrate: --still-px, --hold-s and --timeout-s must be positive and finite, the times at most 1e9 s");
    return 2;
  }

  const input::MappingDef& mapping = target->custom >= 0
                                         ? cfg.input.custom[static_cast<std::size_t>(target->custom)].mapping
                                         : cfg.input.mappings[static_cast<std::size_t>(target->dialect)];
  const float width = cfg.sim.world.width, height = cfg.sim.world.height;
  // The still radius in raw units, through the ranges' scale (a still hand's jitter is a
  // few px of the picture whatever the bridge's unit).
  const double raw_per_px =
      std::min(std::abs(mapping.x_max - mapping.x_min) / width, std::abs(mapping.y_max - mapping.y_min) / height);
  input::CalibratorSettings settings;
  settings.hold_ns = util::seconds_to_ns(o.hold_s);
  settings.still_radius = o.still_px * raw_per_px;
  input::Calibrator calibrator(input::calibration_targets(width, height, o.points == 9 ? 3 : 2), settings);

  const input::TrackerContext context = tracker_context(cfg);
  CalibrationFeed feed(*target, calibrator, mapping, context, log);
  input::InputDef input_def = cfg.input;
  // A mapping switched off (enabled = false, e.g. until it is calibrated) still hears
  // its hands here; nothing it decodes reaches a cloth.
  (target->custom >= 0 ? input_def.custom[static_cast<std::size_t>(target->custom)].mapping
                       : input_def.mappings[static_cast<std::size_t>(target->dialect)])
      .enabled = true;
  input::OscDecoder decoder(input_def, context, feed, feed);
  decoder.set_listener(&feed);
  std::mutex mutex;  // the decoder, the feed and the calibrator, between the network and main threads

  auto tell_next = [&] {
    const std::size_t i = calibrator.current();
    const input::PlanePoint& t = calibrator.targets()[i];
    log.info(util::format_text("target %zu of %zu: hold one %s hand still for %.3g s at (%.0f, %.0f) px%s", i + 1,
                               calibrator.targets().size(), o.dialect.c_str(), o.hold_s, t.x, t.y,
                               corner_name(i, calibrator.targets().size())));
  };

  bool stopped = false;
  if (!o.session.empty()) {
    pcap::PcapReader reader;
    std::string error;
    if (!reader.open(o.session, error)) {
      log.error("calibrate: " + error);
      return 2;
    }
    log.info("calibrating " + target->key_prefix + "transform from " + o.session);
    tell_next();
    pcap::UdpDatagram d;
    std::optional<std::int64_t> origin;
    std::size_t shown = calibrator.current();
    while (!calibrator.done() && reader.next(d)) {
      if (!origin) origin = d.time_ns;
      const std::int64_t t = d.time_ns - *origin;
      if (t > util::seconds_to_ns(o.timeout_s)) break;
      decoder.decode(d.payload.data(), d.payload.size(), input::Sender{d.src_addr, d.src_port, d.dst_port}, t);
      if (!calibrator.done() && calibrator.current() != shown) {
        shown = calibrator.current();
        tell_next();
      }
    }
    if (!reader.warning().empty()) log.warn("calibrate: " + reader.warning());
  } else {
    std::unique_ptr<Frontend> frontend =
        o.headless ? nullptr
                   : open_frontend(cfg, true, "calibrating headless: the log says which target to hold", log, images);
    images.clear();
    if (frontend && !frontend->has_window()) frontend.reset();
    const std::int64_t origin = steady_ns();
    input::UdpListener listener(
        cfg.input.osc, input::UdpListener::Callbacks{[&](const std::uint8_t* d, std::size_t n,
                                                         const input::Sender& from, std::int64_t steady, auto&&...) {
                                                       std::lock_guard lock(mutex);
                                                       decoder.decode(d, n, from, steady - origin);
                                                     },
                                                     [&](std::int64_t steady) {
                                                       std::lock_guard lock(mutex);
                                                       decoder.expire(steady - origin);
                                                     },
                                                     listener_log(log)});
    listener.start();
    if (listener.bound_ports().empty()) {
      log.error("calibrate: no OSC port could be bound (osc.ports), so no hand can be heard");
      return 1;
    }
    log.info("calibrating " + target->key_prefix + "transform: " + std::to_string(calibrator.targets().size()) +
             " targets, inset 10 % from the world box's corners; --timeout-s " + util::format_text("%g", o.timeout_s));
    tell_next();
    std::size_t shown = 0;
    std::int64_t next_silence_note = 5'000'000'000;
    const std::int64_t give_up = util::seconds_to_ns(o.timeout_s);
    std::vector<render::WindowEvent> events;
    sim::ClothView empty_view;
    empty_view.world_width = width;
    empty_view.world_height = height;
    for (;;) {
      const std::int64_t now = steady_ns() - origin;
      render::HudInfo hud;
      {
        std::lock_guard lock(mutex);
        if (calibrator.done()) break;
        if (calibrator.current() != shown) {
          shown = calibrator.current();
          tell_next();
        }
        if (now >= next_silence_note && feed.samples() == 0) {
          log.warn("calibrate: no " + o.dialect + " hand heard yet; check the bridge sends to this machine's " +
                   "osc.ports (`curtain monitor` shows what arrives)");
          next_silence_note = now + 10'000'000'000;
        }
        render::CalibrationScreen& screen = hud.input.calibration;
        screen.active = true;
        for (const auto& t : calibrator.targets())
          screen.targets.push_back({static_cast<float>(t.x), static_cast<float>(t.y)});
        screen.taken = calibrator.taken();
        screen.progress = static_cast<float>(calibrator.progress());
        screen.hands = feed.hands(now);
        screen.message = util::format_text("hold one hand still on target %zu of %zu for %.3g s",
                                           calibrator.current() + 1, calibrator.targets().size(), o.hold_s);
      }
      if (now >= give_up || signals.stop_requested()) {
        stopped = signals.stop_requested();
        break;
      }
      if (frontend) {
        events.clear();
        frontend->poll(events);
        bool quit = false;
        for (const auto& e : events) quit = quit || e.kind == render::WindowEvent::Kind::quit;
        if (quit) {
          stopped = true;
          break;
        }
        frontend->draw(empty_view, hud, render::TuningValues{});
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(16));
    }
    listener.stop();
    if (frontend && !o.screenshot.empty()) {
      std::string error;
      if (!frontend->screenshot(empty_view, o.screenshot, error)) log.warn("calibrate: screenshot: " + error);
    }
  }

  if (!calibrator.done()) {
    log.error(util::format_text("calibrate: no fit: %zu of %zu targets taken (%s)", calibrator.taken(),
                                calibrator.targets().size(),
                                stopped              ? "stopped"
                                : !o.session.empty() ? "the recording ended or passed --timeout-s"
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
  const std::string key = target->key_prefix + "transform";
  const std::string text = transform_text(fit->h);
  log.info(util::format_text(
      "fit from %zu points: residual %.2f px RMS, %.2f px at worst%s", calibrator.pairs().size(), fit->rms_px,
      fit->max_px, calibrator.pairs().size() == 4 ? " (four points fit exactly; --points 9 measures the error)" : ""));
  const config::SaveResult saved = config::save_keys(write_to, {{key, text}});
  if (!saved.ok) {
    log.error("calibrate: " + saved.error);
    print_line(key + " = " + text);
    return 1;
  }
  log.info("wrote " + key + " to " + saved.path + (saved.path != write_to ? " (" + write_to + " is read-only)" : ""));
  print_line(key + " = " + text);
  return 0;
}

}  // namespace curtain::app
