// Sources: every tracked hand (or cursor, or /curtain/pointer id) becomes one entry in a
// bounded table and is mapped, gated and filtered into PointerSamples for the sim.
//
// Identity is (dialect, sender address and port, user or session id, joint). The table
// holds at most `max_sources` entries; a new source beyond that takes the slot of an
// expired one, else evicts the least recently heard one, so a flood of spoofed ids cannot
// grow memory. Timeouts and re-entry follow the sample stamps by the sim's rule
// (sim::timed_out).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "curtain/input/counters.hpp"
#include "curtain/input/input_def.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/input/one_euro.hpp"
#include "curtain/sim/pointer.hpp"

namespace curtain::input {

// A source entering or leaving, for events out (/curtain/pointer/enter|leave) and logs.
struct SourceEvent {
  bool entered = true;  // false: left (timeout, removal, eviction)
  Dialect dialect = Dialect::pointer;
  // "dialect:address:port:user:joint", or "dialect:address:port:user" without a joint
  std::string id;
};

// What the tracker hands on: samples for the sim, events for the outside world.
class SourceSink {
 public:
  virtual ~SourceSink() = default;
  // False when the sample could not be queued (it is then counted as dropped).
  virtual bool sample(const sim::PointerSample& sample) = 0;
  virtual void source_event(const SourceEvent& event) = 0;
};

// What the tracker needs to know about the world and the pointer rules.
struct TrackerContext {
  float world_width = 640.0f;
  float world_height = 480.0f;
  float force_scale = 1.0f;               // pointer.force_scale
  std::int64_t timeout_ns = 500'000'000;  // pointer.timeout_ms
};

// A raw point in world px under mapping `m`: its transform when it has one, else its
// ranges and mirror. nullopt when the point has no finite image.
struct WorldPoint {
  float x = 0.0f, y = 0.0f;
};
std::optional<WorldPoint> map_to_world(const MappingDef& m, const TrackerContext& context, float x, float y);

// One raw observation of a joint, in the dialect's own units.
struct Observation {
  Dialect dialect = Dialect::pointer;
  Sender sender;
  std::string_view user;   // user, body or session id ("" for Synapse: one user)
  std::string_view joint;  // joint name ("" for TUIO and /curtain/pointer)
  float x = 0.0f, y = 0.0f, z = 0.0f;
  bool has_depth = false;  // z holds the distance from the sensor, in metres
  // The depth as the bridge sent it, before its conversion to metres, in `z_unit` ("mm",
  // "m", OSCeleton's "normalised", "the bridge's" for a custom table): what `curtain
  // monitor` prints, so a technician sees the number on the wire.
  float z_sent = 0.0f;
  const char* z_unit = "";
  std::int64_t time_ns = 0;
  // Set by /curtain/pointer's optional 4th argument; otherwise the mapping decides: tear
  // for a joint in its tear_joints, else its action.
  bool action_given = false;
  sim::PointerAction action = sim::PointerAction::influence;
  // For Dialect::custom: the index of its mapping in InputDef::custom.
  std::int16_t custom = -1;
  // The bridge sends nothing for a source that holds still and says when it ends (the
  // TUIO alive list): its samples carry the mapping's own timeout and a spread limit.
  bool held_while_silent = false;
};

// What became of one observation, for `curtain monitor` and the raw-input overlay.
enum class Verdict : std::uint8_t {
  accepted,      // a sample went to the cloth, acting
  gate,          // a sample went to the cloth, but the gate measured it outside its limits: it does nothing
  no_torso,      // the same, the torso-distance gate having no fresh torso (none yet, or none for 1 s)
  no_depth,      // the same, the gate needing a depth the bridge did not send
  disabled,      // the mapping is off (mapping.<dialect>.enabled = false)
  invalid,       // not finite, all zero (a lost joint), or no finite world position
  out_of_range,  // a world width or more outside the box: forged or broken
  queue_full,    // the sim's queue was full; counted in queue_dropped
};
const char* verdict_name(Verdict v);

// The gate's reading for one observation: the depth, or the distance in front of the
// torso, against [gate_min_m, gate_max_m].
// A depth from the wire: as the bridge sent it, in `unit`, and in metres (for the gates).
struct Depth {
  float sent = 0.0f;
  float m = 0.0f;
  const char* unit = "m";
};

struct GateReading {
  enum class Missing : std::uint8_t { nothing, depth, torso };
  bool open = true;
  bool measured = false;  // `value` holds a reading (false: no gate, or no depth/torso)
  float value_m = 0.0f;
  Missing missing = Missing::nothing;  // why a gate that wants a reading has none
};

// What a gate's reading makes of a sample: accepted when open, else gate, no_torso or
// no_depth.
Verdict gate_verdict(const GateReading& gate);

struct ObservationReport {
  const Observation& observation;
  std::string_view source;          // the source's identity, "" when none was made
  std::optional<WorldPoint> world;  // after the mapping, before the filter
  Verdict verdict = Verdict::accepted;
  GateReading gate;
};

// Told about every observation and eviction, on the decoding thread. For tools that show
// what the tracker sees; the tracker works the same with none.
class ObservationListener {
 public:
  virtual ~ObservationListener() = default;
  virtual void observed(const ObservationReport& report) = 0;
  // A source lost its slot to a new one (the table was full).
  virtual void evicted(std::string_view source) { (void)source; }
};

class SourceTracker {
 public:
  SourceTracker(const InputDef& def, const TrackerContext& context, SourceSink& sink, OscCounters& counters);

  // Applies new settings; sources keep their slots and filters restart.
  void configure(const InputDef& def, const TrackerContext& context);

  // Maps, gates, filters and forwards one observation.
  void observe(const Observation& o);
  // nullptr for none (the default).
  void set_listener(ObservationListener* listener) { listener_ = listener; }
  // Records a torso depth (metres) for the torso-distance gate of (dialect, sender, user).
  void observe_torso(Dialect dialect, const Sender& sender, std::string_view user, float depth_m, std::int64_t time_ns);
  // The source left (TUIO alive list, OSCeleton /lost_user, Synapse tracking lost).
  void remove(Dialect dialect, const Sender& sender, std::string_view user, std::string_view joint,
              std::int64_t time_ns, std::int16_t custom = -1);
  // The bridge says the source is still there without sending a new position (a TUIO
  // alive list naming a cursor held still): it stays for as long as the bridge keeps
  // saying so. Once half its timeout has passed since its last sample, that sample goes to
  // the sim again, stamped `time_ns` (no motion: the same target), so the sim's timeout
  // and the tracker's agree. A source that already timed out stays ended.
  void hold(Dialect dialect, const Sender& sender, std::string_view user, std::string_view joint, std::int64_t time_ns);
  // Every source of (dialect, sender, user), whatever the joint.
  void remove_user(Dialect dialect, const Sender& sender, std::string_view user, std::int64_t time_ns,
                   std::int16_t custom = -1);
  // How long a held, silent source's motion is spread at most when it moves again (one
  // frame of a 10 Hz tracker): after a hold of seconds the move happened in one frame.
  static constexpr std::int64_t kHeldSpreadLimitNs = 100'000'000;
  // Ends sources silent for the timeout at `now_ns` (counters and leave events only:
  // the sim times them out by the same rule on its own).
  void expire(std::int64_t now_ns);

  SourceCounters counters() const;
  // The dialect of the source in `slot`, or mouse for the mouse's slot.
  Dialect dialect_of_slot(std::uint32_t slot) const;
  std::size_t capacity() const { return slots_.size(); }
  // The slot the mouse uses: the one after the table. The sim has capacity() + 1 slots,
  // so the mouse never shares a slot with a tracked source, whatever max_sources is now.
  std::uint32_t mouse_slot() const { return static_cast<std::uint32_t>(slots_.size()); }

 private:
  struct Source {
    std::string key;              // identity; "" for a free slot
    std::size_t user_length = 0;  // key's first part, up to the joint: its entry in by_user_
    Dialect dialect = Dialect::pointer;
    std::int16_t custom = -1;
    std::string table;            // for Dialect::custom: its table's name (custom's index may move)
    std::int64_t timeout_ns = 0;  // its mapping's, else pointer.timeout_ms
    std::uint32_t generation = 0;
    bool active = false;
    std::int64_t last_ns = 0;
    OneEuroFilter filter_x, filter_y;
    bool emitted = false;
    float sent_x = 0.0f, sent_y = 0.0f;  // last position sent to the sim
    std::int64_t sent_ns = 0;
    sim::PointerSample last_sample;  // the newest sent to the sim, for hold()
  };
  struct Torso {
    float depth_m;
    std::int64_t time_ns;
  };

  std::string identity(Dialect d, std::int16_t custom, const Sender& s, std::string_view user,
                       std::string_view joint) const;
  const MappingDef& mapping_of(Dialect d, std::int16_t custom) const;
  std::int16_t custom_index(const std::string& table) const;  // in def_.custom; -1 when none
  std::int64_t timeout_of(const MappingDef& m) const { return m.timeout_ns > 0 ? m.timeout_ns : context_.timeout_ns; }
  std::uint32_t slot_for(const std::string& key, std::size_t user_length, Dialect d, std::int64_t now_ns);
  void forget_user_slot(const Source& s, std::uint32_t slot);
  void end(Source& s, std::uint32_t slot, std::int64_t time_ns, bool send_end_sample);
  GateReading read_gate(const MappingDef& m, const Observation& o) const;
  void report(const Observation& o, std::string_view source, std::optional<WorldPoint> world, Verdict verdict,
              GateReading gate = {}) const;
  void reset_filter(Source& s, const MappingDef& m);
  // The source's identity as events and tools show it.
  static std::string_view shown_id(const Source& s);

  InputDef def_;
  TrackerContext context_;
  SourceSink& sink_;
  OscCounters& counters_;
  std::vector<Source> slots_;
  std::unordered_map<std::string, std::uint32_t> by_key_;
  // (dialect, sender, user) → its sources' slots, ascending: remove_user costs what it
  // removes, not a scan of the table (a /count or an alive list ends many at once).
  std::unordered_map<std::string, std::vector<std::uint32_t>> by_user_;
  std::unordered_map<std::string, Torso> torsos_;  // bounded: cleared when it grows past a limit
  SourceCounters source_counters_;
  MappingDef removed_custom_;  // for sources of a custom mapping a reload removed
  ObservationListener* listener_ = nullptr;
};

}  // namespace curtain::input
