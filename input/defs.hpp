// Settings of the input side: listeners, access control, and one mapping per dialect that
// turns a bridge's coordinates into world px. Units, ranges and defaults are given at
// each field, the range as code (a `<field>_range` member); config/schema.cpp validates
// them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "server/sim/pointer.hpp"
#include "server/sim/value_range.hpp"

namespace curtain::input {

// The one list of dialects: a new one goes before mouse, which stays last (it has no
// mapping), and gets its name in dialect_name() and its defaults in defs.cpp.
enum class Dialect : std::uint8_t { synapse, osceleton, tuio, kinectv2, pointer, mouse };
inline constexpr std::size_t kDialectCount = static_cast<std::size_t>(Dialect::mouse) + 1;
// Dialects that arrive over OSC and have a mapping table in the config: all but the
// mouse, in enum order, so a dialect's mapping is at its own index.
inline constexpr auto kOscDialects = [] {
  std::array<Dialect, kDialectCount - 1> dialects{};
  for (std::size_t i = 0; i < dialects.size(); ++i) dialects[i] = static_cast<Dialect>(i);
  return dialects;
}();
const char* dialect_name(Dialect d);

// When a tracked hand acts on the cloth.
enum class GateMode : std::uint8_t {
  none,            // always
  depth,           // its depth (distance from the sensor) is within [gate_min_m, gate_max_m]
  torso_distance,  // it is [gate_min_m, gate_max_m] in front of the torso (toward the sensor)
};

struct MappingDef {
  // Accept this dialect at all. Default true.
  bool enabled = true;
  // Joint names used as pointers, in the bridge's own spelling. Default: the two hands.
  // Ignored by TUIO (every cursor is used) and /curtain/pointer (every id is used).
  std::vector<std::string> joints;
  // Joints of `joints` that tear instead of doing what `action` says, so one visitor can
  // cut with one hand while the other pushes (as the mouse's two buttons do), e.g.
  // ["lefthand"]. Each must also be in `joints` (config/load.cpp refuses it otherwise);
  // the gate applies to them too. Only the dialects with joints (Synapse, OSCeleton,
  // KinectV2-OSC) have the key. Default [] (every joint does what `action` says).
  std::vector<std::string> tear_joints;
  // Calibration: the input coordinate that maps to the left / right edge of the world
  // box, in the dialect's units (Synapse px, OSCeleton and TUIO 0..1, KinectV2 metres).
  // A reversed range flips the axis. Defaults per dialect (see default_mappings()).
  float x_min = 0.0f, x_max = 1.0f;
  // Input coordinates of the top / bottom edge of the world box.
  float y_min = 0.0f, y_max = 1.0f;
  // The range of each of x_min, x_max, y_min and y_max.
  static constexpr sim::ValueRange calibration_range{-1e6, 1e6};
  // Mirror horizontally after calibration (for a sensor that faces away). Default false.
  bool mirror = false;
  // What the mapped pointers do, except the joints in `tear_joints`. Default influence.
  sim::PointerAction action = sim::PointerAction::influence;
  // Activation gate (needs depth; the torso gate also needs a torso joint, which
  // Synapse, OSCeleton and KinectV2-OSC have). Default none.
  GateMode gate = GateMode::none;
  // Gate window, metres. Defaults 0.25 .. 10.
  float gate_min_m = 0.25f;
  float gate_max_m = 10.0f;
  static constexpr sim::ValueRange gate_range{-10, 10};  // of gate_min_m and gate_max_m
  // One Euro filter on the mapped position (Casiez et al. 2012). min_cutoff in Hz: lower
  // removes more jitter from a still hand; 0 turns the filter off. Default 1.0.
  float filter_min_cutoff_hz = 1.0f;
  static constexpr sim::ValueRange filter_min_cutoff_hz_range{0, 100};
  // Speed coefficient, 1/px: higher follows fast moves with less lag. Default 0.02.
  float filter_beta = 0.02f;
  static constexpr sim::ValueRange filter_beta_range{0, 10};
  // Cutoff of the speed estimate, Hz. Default 1.0.
  float filter_d_cutoff_hz = 1.0f;
  static constexpr sim::ValueRange filter_d_cutoff_hz_range{0.01, 100};
  // Moves smaller than this from the last position sent to the cloth are ignored,
  // world px. Default 1.5.
  float dead_zone_px = 1.5f;
  static constexpr sim::ValueRange dead_zone_px_range{0, 1000};
  // Fastest a pointer may move, world px/s; faster samples are limited to it (a tracker
  // glitch must not whip the cloth). Default 6000.
  float max_speed_px_s = 6000.0f;
  static constexpr sim::ValueRange max_speed_px_s_range{
      .min = 0, .max = 1e9, .min_exclusive = true};
  // Multiplies pointer.force_scale for this dialect. Default 1.
  float force_scale = 1.0f;
  static constexpr sim::ValueRange force_scale_range{0, 100};
};

// The default mapping of every OSC dialect, indexed by Dialect.
std::array<MappingDef, kOscDialects.size()> default_mappings();

struct OscDef {
  // Address the listeners bind to. Default "127.0.0.1" (loopback only; binding a LAN
  // address logs a warning naming the allow lists).
  std::string bind = "127.0.0.1";
  // UDP ports; every port decodes every dialect. Default 12345 (Synapse, KinectV2-OSC),
  // 7110 (OSCeleton), 3333 (TUIO). An empty list disables OSC input.
  std::vector<int> ports = {12345, 7110, 3333};
  static constexpr sim::ValueRange ports_range{1, 65535};  // of each port
  // "host:port" that receives the Synapse keep-alives; "" turns them off.
  // Default "127.0.0.1:12346" (Synapse's own input port).
  std::string synapse_keepalive = "127.0.0.1:12346";
  // Datagrams larger than this are counted as oversized and dropped, bytes. Default 8192
  // (TUIO splits its bundles at 4096).
  int max_datagram = 8192;
  // 65507 is the largest UDP payload over IPv4.
  static constexpr sim::ValueRange max_datagram_range{64, 65507};
  // Kernel receive buffer per socket, bytes. Default 4 MiB: a 30 Hz burst of six bodies
  // is a few kB, so bursts are never dropped.
  int receive_buffer = 4 * 1024 * 1024;
  static constexpr sim::ValueRange receive_buffer_range{65536, 64.0 * 1024 * 1024};
};

struct ControlDef {
  // Senders whose control messages (/curtain/reset, /curtain/gravity, /curtain/set,
  // /curtain/status) are honoured. Default ["127.0.0.1"].
  std::vector<std::string> allow = {"127.0.0.1"};
  // Most /curtain/status replies per second, over all senders (a token bucket with one
  // second of burst). A reply is about 60 times the request's size, so an unbounded
  // reply rate would make curtain an amplifier for spoofed requests. Beyond it requests
  // are counted and not answered. 0 never replies. Default 10.
  double max_replies_per_s = 10.0;
  static constexpr sim::ValueRange max_replies_per_s_range{0, 1000};
};

struct InputDef {
  OscDef osc;
  ControlDef control;
  // Senders whose input is accepted; empty accepts any. Default [].
  std::vector<std::string> allow;
  // Most sources tracked at once; the oldest is evicted beyond it. Default 64.
  int max_sources = 64;
  static constexpr sim::ValueRange max_sources_range{1, 4096};
  // Samples waiting for the sim; beyond it samples are dropped and counted.
  // Default 65536.
  int queue_capacity = 65536;
  static constexpr sim::ValueRange queue_capacity_range{64, 1e6};
  // One mapping per OSC dialect, indexed by Dialect.
  std::array<MappingDef, kOscDialects.size()> mappings = default_mappings();
  // Force scale of the mouse, multiplying pointer.force_scale. Default 1.
  float mouse_force_scale = 1.0f;
  static constexpr sim::ValueRange mouse_force_scale_range{0, 100};
};

}  // namespace curtain::input
