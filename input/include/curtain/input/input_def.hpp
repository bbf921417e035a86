// Settings of the input side: listeners, access control, and one mapping per dialect that
// turns a bridge's coordinates into world px. Units, ranges and defaults are given at
// each field, the range as code (a `<field>_range` member); config/src/schema.cpp validates
// them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "curtain/sim/pointer.hpp"
#include "curtain/sim/value_range.hpp"

namespace curtain::input {

// The one list of dialects. A built-in one goes before pointer and gets its name in
// dialect_name() and its defaults in defs.cpp; custom (the [custom.<name>] mappings of
// the config) and mouse stay last: neither has a built-in mapping table.
enum class Dialect : std::uint8_t {
  synapse,     // Synapse (Kinect v1): /<joint>_pos_screen
  osceleton,   // Sensebloom OSCeleton (OpenNI): /joint ,sifff and its -k, -q, -n, -xr modes
  nuitrack,    // gogo2/nuitrack-osceleton: /joint ,isfff
  osceleton2,  // Zillode/OSCeleton-KinectSDK2 (Kinect v2): /osceleton2/joint ,siiffffd
  kinectv2,    // KinectV2-OSC: /bodies/<id>/joints/<Name> ,fff[s]
  azure,       // adenprince/azure-kinect-osc: /bodies/<i>/joints/<0..31> ,fff or ,fffffff
  tuio,        // TUIO 1.1: /tuio/2Dcur, /tuio/2Dobj, /tuio/2Dblb
  tuio2,       // TUIO 2.0: /tuio2/frm, ptr, tok, bnd, alv
  mediapipe,   // cansik/mediapipe-osc: /mediapipe/pose, /mediapipe/hands
  ofxsynapse,  // pierrep/ofxSynapse: /joint ,sff with camel-case names, screen px
  kinect2osc,  // szymonkaliski/Kinect2OSC: /count, /centroid/<i> ,ff
  nimate,      // Delicode NI mate: /<Joint_Name>[_<user>] ,fff or 7 floats, /NI_mate_sync
  pointer,     // /curtain/pointer ,sff[i]
  custom,      // a [custom.<name>] mapping declared in the config
  mouse,
};
inline constexpr std::size_t kDialectCount = static_cast<std::size_t>(Dialect::mouse) + 1;
// Dialects with a built-in mapping table in the config ([mapping.<dialect>]): all before
// custom, in enum order, so a dialect's mapping is at its own index.
inline constexpr auto kOscDialects = [] {
  std::array<Dialect, static_cast<std::size_t>(Dialect::custom)> dialects{};
  for (std::size_t i = 0; i < dialects.size(); ++i) dialects[i] = static_cast<Dialect>(i);
  return dialects;
}();
const char* dialect_name(Dialect d);

// A source's id (user, body, cursor, TUIO source name) and joint name are cut to their
// first 64 bytes where they enter the decoder (an argument, an address part), so a forged
// 60 kB id costs no more than a real one in the source table and in every key and event;
// the config refuses longer joint names.
inline constexpr std::size_t kMaxNameBytes = 64;

// How Sensebloom OSCeleton's /joint coordinates are scaled.
enum class OsceletonCoordinates : std::uint8_t {
  automatic,   // normalised unless z is beyond the normalised range (z > 8: raw mm, -xr)
  normalised,  // OSCeleton's default: x = (1280 - X)/2560, y = (960 - Y)/1920, z = Z·7.8125/10000
  raw_mm,      // -xr: OpenNI millimetres, X right, Y up, Z away
};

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
  // For TUIO 1.1 the profiles ("2Dcur", "2Dobj", "2Dblb") and for TUIO 2.0 the
  // components ("ptr", "tok", "bnd") whose entries are pointers. Not used by
  // /curtain/pointer and Kinect2OSC (every id is a pointer).
  std::vector<std::string> joints;
  // At most this many in `joints` and in `tear_joints`, none twice: each message is
  // matched against them, and MediaPipe's and Synapse's keep-alives go out per joint.
  // MediaPipe, with the most, names 33 pose and 21 hand landmarks.
  static constexpr std::size_t kMaxJoints = 64;
  // Joints of `joints` that tear instead of doing what `action` says, so one visitor can
  // cut with one hand while the other pushes (as the mouse's two buttons do), e.g.
  // ["lefthand"]. Each must also be in `joints` (config/src/load.cpp refuses it otherwise);
  // the gate applies to them too. Only the dialects with joints (Synapse, OSCeleton,
  // KinectV2-OSC) have the key. Default [] (every joint does what `action` says).
  std::vector<std::string> tear_joints;
  // Calibration: the input coordinate that maps to the left / right edge of the world
  // box, in the dialect's units (Synapse px, OSCeleton and TUIO 0..1, KinectV2 metres;
  // docs/bridges.md lists every dialect's).
  // A reversed range flips the axis. Defaults per dialect (see default_mappings()).
  float x_min = 0.0f, x_max = 1.0f;
  // Input coordinates of the top / bottom edge of the world box.
  float y_min = 0.0f, y_max = 1.0f;
  // The range of each of x_min, x_max, y_min and y_max.
  static constexpr sim::ValueRange calibration_range{-1e6, 1e6};
  // Mirror horizontally after calibration (for a sensor that faces away). Default false.
  bool mirror = false;
  // A row-major 3x3 homography from the raw (x, y) to world px (input/include/curtain/input/homography.hpp),
  // for a sensor that is not square to the image; `curtain calibrate` fits it. When set
  // (nine finite numbers, invertible) it replaces x_min .. y_max and mirror.
  // Default [] (the ranges map).
  std::vector<double> transform;
  // What the mapped pointers do, except the joints in `tear_joints`. Default influence.
  sim::PointerAction action = sim::PointerAction::influence;
  // Activation gate. It needs depth, which the skeleton bridges send (Synapse, OSCeleton
  // but not its -k mode, nuitrack, OSCeleton-KinectSDK2, KinectV2-OSC, Azure Kinect, NI
  // mate; has_gate() says which); the torso gate also uses that bridge's torso joint
  // (torso_joint()). Default none.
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
  static constexpr sim::ValueRange max_speed_px_s_range{.min = 0, .max = 1e9, .min_exclusive = true};
  // Multiplies pointer.force_scale for this dialect. Default 1.
  float force_scale = 1.0f;
  static constexpr sim::ValueRange force_scale_range{0, 100};
  // A source silent this long has left, ns (keyed in ms); 0 uses pointer.timeout_ms.
  // Default 0; TUIO 1.1 and 2.0 default to kHeldCursorBackstopNs: their alive lists say
  // when a cursor ends, a cursor an alive list names stays however long it is still, and
  // a server sends nothing at all while nothing moves, so this is only the backstop for a
  // tracker that died without its last, empty alive list.
  std::int64_t timeout_ns = 0;
  // Two minutes: longer than a visitor holds a finger still on a table, short enough that
  // a crashed tracker's cursors do not hold the cloth for the rest of the day.
  static constexpr std::int64_t kHeldCursorBackstopNs = 120'000'000'000;
  static constexpr sim::ValueRange timeout_ms_range{0, 86'400'000};  // ms, up to a day
  // OSCeleton only: how its /joint coordinates are scaled. Default automatic.
  OsceletonCoordinates coordinates = OsceletonCoordinates::automatic;
  // OSCeleton only: the -mz and -oz OSCeleton was started with (its z is
  // oz + mz·Z·7.8125/10000), so the depth gates get metres. -mx, -my, -ox and -oy are
  // absorbed by x_min .. y_max. Defaults 1 and 0.
  float z_multiplier = 1.0f;
  static constexpr sim::ValueRange z_multiplier_range{.min = 0, .max = 1e6, .min_exclusive = true};
  float z_offset = 0.0f;
  static constexpr sim::ValueRange z_offset_range{-1e6, 1e6};
};

// A bridge curtain does not know, declared in the config as [custom.<name>]: which
// messages carry its points and where in them the id, joint and coordinates are. Its
// samples go through the same tracker, filter, gate and counters as a built-in
// dialect's, with `mapping`'s calibration, filter and gate.
struct CustomMappingDef {
  // The table's name, [custom.<name>]: letters, digits, '_' and '-', at most 32.
  std::string name;
  // The OSC address pattern, '/'-separated parts: a literal part, "*" (any one part),
  // "{id}" (any one part, which names the source) or "{joint}" (names the joint), e.g.
  // "/hands/{id}/{joint}". Required.
  std::string address;
  // The type tags the message must have, without the ',' (e.g. "sfff"); "" accepts any
  // whose coordinate arguments are numbers. Default "".
  std::string types;
  // Argument indices, from 0; -1 for none. id and joint may instead come from the address.
  // Defaults: id -1, joint -1, x 0, y 1, z -1.
  int id_arg = -1;
  int joint_arg = -1;
  int x_arg = 0;
  int y_arg = 1;
  int z_arg = -1;
  static constexpr sim::ValueRange arg_range{-1, 1023};  // of every *_arg
  // Several points in one message (MediaPipe packs 21 landmarks): point k's arguments
  // start `stride` × k after the first point's, and its joint is points_names[k] (or k).
  // Defaults 1 and 0.
  int points = 1;
  static constexpr sim::ValueRange points_range{1, 256};
  int stride = 0;
  static constexpr sim::ValueRange stride_range{0, 1023};
  std::vector<std::string> point_names;
  // z to metres for the depth gate (0.001 for mm). Default 1.
  float z_to_m = 1.0f;
  static constexpr sim::ValueRange z_to_m_range{.min = 0, .max = 1e6, .min_exclusive = true};
  // The message that ends a user (all its joints), e.g. "/lost_user", and the argument
  // holding the user's id (-1: the id is the address part "{id}", or the only user).
  // Default "" (users end by timeout only).
  std::string end_address;
  int end_id_arg = -1;
  // Messages that start a user or carry nothing curtain uses: claimed, so they are not
  // counted as unknown. Default [].
  std::vector<std::string> ignore_addresses;
  // Calibration, filter, gate and action, as for a built-in dialect. Defaults: ranges
  // 0..1, every joint is a pointer (joints []).
  MappingDef mapping;
};

// The default mapping of every OSC dialect, indexed by Dialect.
std::array<MappingDef, kOscDialects.size()> default_mappings();
// What a dialect's messages carry, for the config's keys and docs/bridges.md's table.
bool has_joints(Dialect d);  // joint names (or TUIO profiles) to choose from
bool has_gate(Dialect d);    // a depth, so the gates can work (custom: with z_arg)
// The joint whose depth the torso gate compares with ("" when there is none).
const char* torso_joint(Dialect d);
// The unit of x_min .. y_max, e.g. "depth-image px" or "normalised".
const char* coordinate_unit(Dialect d);

struct OscDef {
  // Address the listeners bind to. Default "127.0.0.1" (loopback only; binding a LAN
  // address logs a warning naming the allow lists).
  std::string bind = "127.0.0.1";
  // UDP ports; every port decodes every dialect. Default: the bridges' own defaults,
  // 12345 (Synapse, KinectV2-OSC, azure-kinect-osc), 7110 (OSCeleton and its forks,
  // ofxSynapse), 3333 (TUIO, Kinect2OSC), 7500 (mediapipe-osc), 7000 (NI mate). An empty
  // list disables OSC input.
  std::vector<int> ports = {12345, 7110, 3333, 7500, 7000};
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
  // The port /curtain/status replies go to, at the requesting sender's own address (never
  // another host's): for a client that sends from one socket and listens on another
  // (oscsend and oscdump; Max's udpsend and udpreceive). A request's own port argument
  // (/curtain/status ,i PORT) wins. 0, the default: the port the request came from.
  int reply_port = 0;
  static constexpr sim::ValueRange reply_port_range{0, 65535};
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
  // One mapping per built-in OSC dialect, indexed by Dialect.
  std::array<MappingDef, kOscDialects.size()> mappings = default_mappings();
  // The [custom.<name>] mappings, in the order the config declares them. Default none.
  std::vector<CustomMappingDef> custom;
  static constexpr std::size_t kMaxCustom = 16;
  // Force scale of the mouse, multiplying pointer.force_scale. Default 1.
  float mouse_force_scale = 1.0f;
  static constexpr sim::ValueRange mouse_force_scale_range{0, 100};
};

}  // namespace curtain::input
