// The whole configuration: the Def structs of every module, plus the app's own settings,
// which like the modules' give each numeric field's range as code (a `<field>_range`).
// One schema (schema.hpp) describes every key; loading, --set, validation, the printed
// defaults and docs/config.md's key table all come from it.
//
// Where a key lives: the key `section.name` is the field `name` of the struct for
// `section`. The sections the cloth core reads live in `sim`: cloth → sim.cloth, world →
// sim.world, sim → sim.step, pointer → sim.pointer, tear → sim.tear. The input's live in
// `input`: input → input, osc → input.osc, control → input.control, mapping.<dialect> →
// input.mappings[dialect]. The rest are top-level: events, replay, record, reset, log,
// config, render. Durations are stored in ns and keyed in the key's unit (sim.timestep_ms →
// sim.step.timestep_ns). Two keys are named for what they mean to a user rather than
// where they live: pointer.mouse_force_scale is input.mouse_force_scale (the mouse is an
// input source) and sim.sleep_after_s is sim.step.sleep_delay_ns. The keys of adaptive
// quality (sim.quality, sim.ladder, sim.quality_budget, sim.quality_dwell_s) are the app's
// `quality`: the sim only ever sees one level's h, K and link solve. The schema
// (schema.cpp) is the one place that maps keys to fields.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curtain/input/input_def.hpp"
#include "curtain/render/render_def.hpp"
#include "curtain/sim/sim_def.hpp"
#include "curtain/sim/value_range.hpp"

namespace curtain::config {

struct EventsDef {
  // "host:port" receivers of /curtain/tear, /curtain/pointer/enter|leave, /curtain/reset.
  // Default [] (no events). At most kMaxTargets: every event goes to each, so the list
  // multiplies what one datagram can send.
  std::vector<std::string> targets;
  static constexpr std::size_t kMaxTargets = 16;
  // Most events sent per second, each to every target (a token bucket with one second
  // of burst). Beyond it enter/leave events are dropped and counted; tears are added to
  // the next event that goes out, so no tear goes uncounted. A flood of forged sources
  // cannot turn into a flood of events. Default 200.
  double max_per_s = 200.0;
  static constexpr sim::ValueRange max_per_s_range{1, 1e5};
};

struct ReplayDef {
  // Longest quiet gap between two recorded datagrams that replay simulates in full,
  // seconds. A longer forward jump (a corrupt timestamp, or a night with nobody there)
  // is shortened to this and counted; a jump backwards by more than 1 s is held at the
  // previous time and counted. After 600 s without input the cloth has settled and slept,
  // so a longer gap adds sim time but changes nothing else. Default 600.
  double max_gap_s = 600.0;
  static constexpr sim::ValueRange max_gap_s_range{1, 604800};  // 1 s to a week
};

struct RecordDef {
  // --record never overwrites: an existing file is moved to visit.1.pcap (visit.1.pcap
  // to visit.2.pcap, and so on) before a new one starts. This many files are kept in
  // all, the current one included; the oldest beyond it is deleted. Default 10.
  int keep = 10;
  static constexpr sim::ValueRange keep_range{2, 10000};
  // Start a new file (rotating the others) once the current one reaches this size, MB
  // (10^6 bytes); 0 never does. Default 100: with the default keep, a recording never
  // takes more than about 1 GB, however long the piece runs. When set, at least
  // rotate_mb_floor: no flood or setting can make every datagram start a file.
  double rotate_mb = 100.0;
  static constexpr sim::ValueRange rotate_mb_range{0, 1e6};
  static constexpr double rotate_mb_floor = 1.0;
  // Start a new file after this long, seconds; 0 never does. Default 0 (by size only).
  // 86400 gives one file a day. At least 1 s when set: a file never rotates more than
  // once a second by age (nor by size: server/app/runtime/include/curtain/app/recording.hpp, kMinFileAgeNs).
  double rotate_s = 0.0;
  static constexpr sim::ValueRange rotate_s_range{0, 1e8};
  static constexpr double rotate_s_floor = 1.0;
};

struct ResetDef {
  // Restart after this long with no source while the cloth is torn, seconds. 0 turns
  // the rule off. Default 120.
  double idle_s = 120.0;
  static constexpr sim::ValueRange idle_s_range{0, 1e6};
  // Restart when more than this fraction of the links is torn. 0 turns the rule off.
  // Default 0.5.
  double torn_fraction = 0.5;
  static constexpr sim::ValueRange torn_fraction_range{0, 1};
};

struct LogDef {
  // One status line every this many seconds; 0 turns it off. Default 60.
  double status_s = 60.0;
  static constexpr sim::ValueRange status_s_range{0, 1e6};
  // "debug", "info", "warn" or "error". Default "info".
  std::string level = "info";
};

struct ConfigFileDef {
  // The file `s` writes the values tuned on site into, loaded on top of this config file
  // at every start and reload (and under --set). A relative path is taken from the config
  // file's folder. "" (the default): `s` writes into the config file itself, as from a
  // checkout. The package's /etc/curtain/curtain.toml names /var/lib/curtain/tuned.toml,
  // so the service never rewrites the administrator's file. Set in the config file or by
  // --set only: the tuned file, the panel and /curtain/set cannot move it.
  std::string tuned_path;
  static constexpr std::size_t kMaxPathBytes = 4096;
};

// One rung of sim.ladder: what a level of adaptive quality runs the sim at.
struct QualityLevel {
  std::int64_t timestep_ns = 15'000'000;  // h, in its key's ms like sim.timestep_ms
  int iterations = 3;                     // K
  sim::LinkSolve link_solve = sim::LinkSolve::exact;
  bool operator==(const QualityLevel&) const = default;
};

// Adaptive quality: trading accuracy for time when the machine cannot keep up
// (docs/configuration.md, Adaptive quality; the rules: server/app/runtime's
// QualityController).
struct QualityDef {
  enum class Mode : std::uint8_t {
    fixed,     // sim.timestep_ms, sim.iterations and sim.link_solve, whatever the cost
    adaptive,  // a level of the ladder, stepped down when the substeps fall behind
  };
  Mode mode = Mode::fixed;
  // From the most accurate level to the cheapest, each on the Pareto front of the cloth
  // (`curtain sweep --ladder` writes one). Level 0 is where adaptive starts. The default is
  // the default curtain's front under the scripted hands from the fixed default (h = 15 ms,
  // K = 3) down, as `bench/sweep_scenes.sh ladder` wrote it (docs/results/sweep-ladder.toml;
  // what each level costs a visitor: docs/performance.md).
  std::vector<QualityLevel> ladder = {
      {15'000'000, 3, sim::LinkSolve::exact}, {15'000'000, 2, sim::LinkSolve::exact},
      {20'000'000, 2, sim::LinkSolve::exact}, {15'000'000, 1, sim::LinkSolve::exact},
      {20'000'000, 1, sim::LinkSolve::exact}, {30'000'000, 1, sim::LinkSolve::exact},
  };
  static constexpr std::size_t kMaxLevels = 16;
  // The share of wall time the substeps may take, measured over a window: above it the
  // level steps down; a level is stepped up to only when it is predicted to need at most
  // 0.6 of it (QualityController::kUpMargin). The rest of a frame is for drawing.
  // Default 0.8.
  double budget = 0.8;
  static constexpr sim::ValueRange budget_range{.min = 0, .max = 1, .min_exclusive = true};
  // The least time at a level before stepping up, seconds (doubled after each step up
  // that had to be taken back, so a level that does not fit is not tried every few
  // seconds). Default 5.
  double dwell_s = 5.0;
  static constexpr sim::ValueRange dwell_s_range{0.5, 3600};
};

struct Config {
  sim::SimDef sim;
  QualityDef quality;
  input::InputDef input;
  EventsDef events;
  ReplayDef replay;
  RecordDef record;
  ResetDef reset;
  LogDef log;
  ConfigFileDef config;
  render::RenderDef render;
};

}  // namespace curtain::config
