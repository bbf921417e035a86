#include "input/osc_input.hpp"

#include <algorithm>
#include <array>
#include <string>

#include <oscpack/osc/OscException.h>
#include <oscpack/osc/OscReceivedElements.h>

#include "input/net_address.hpp"
#include "input/osc_scan.hpp"

namespace curtain::input {

namespace {

constexpr std::size_t kMaxArguments = 1024;  // a TUIO alive list longer than this is a flood
constexpr std::size_t kMaxTuioSenders = 64;

// Depth units of each bridge, to metres (for the gates).
constexpr float kSynapseDepthToM = 0.001f;      // /<joint>_pos_screen z is mm
constexpr float kOsceletonDepthToM = 1.28f;     // z = Z_mm·7.8125/10000
constexpr float kKinectV2DepthToM = 1.0f;       // camera space, metres

constexpr std::array<std::string_view, 16> kSynapseJoints = {
    "righthand", "lefthand", "rightelbow", "leftelbow", "rightknee", "leftknee",
    "rightfoot", "leftfoot", "head", "torso", "neck", "leftshoulder",
    "rightshoulder", "lefthip", "righthip", "closesthand"};

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}
bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::uint32_t> parse_addresses(const std::vector<std::string>& list) {
  std::vector<std::uint32_t> out;
  for (const auto& s : list) {
    if (auto a = parse_ipv4(s)) out.push_back(*a);
  }
  return out;
}

}  // namespace

// One message as plain values: the dialect code never touches oscpack, so every
// oscpack exception is caught where the bytes are parsed.
class OscInput::Message {
 public:
  struct Arg {
    char tag = 0;
    std::int32_t i = 0;
    float f = 0.0f;
    std::string_view s;
  };
  std::string_view address;
  std::string_view tags;  // without the leading ','
  std::vector<Arg> args;

  bool has_tags(std::string_view expected) const { return tags == expected; }
};

OscInput::OscInput(const InputDef& def, const TrackerContext& context, SourceSink& sources,
                   ControlSink& control)
    : def_(def), context_(context), tracker_(def, context, sources, counters_), control_(control) {
  configure(def, context);
}

void OscInput::configure(const InputDef& def, const TrackerContext& context) {
  def_ = def;
  context_ = context;
  tracker_.configure(def, context);
  control_allow_ = parse_addresses(def.control.allow);
  input_allow_ = parse_addresses(def.allow);
}

bool OscInput::allowed(const std::vector<std::uint32_t>& list, std::uint32_t address) const {
  return std::find(list.begin(), list.end(), address) != list.end();
}

DatagramOutcome OscInput::decode(const std::uint8_t* bytes, std::size_t size, const Sender& sender,
                                 std::int64_t arrival_ns) {
  ++counters_.datagrams;
  if (size > static_cast<std::size_t>(def_.osc.max_datagram)) {
    ++counters_.oversized;
    return DatagramOutcome::oversized;
  }
  if (scan_packet(bytes, size) != ScanResult::ok) {
    ++counters_.malformed;
    return DatagramOutcome::malformed;
  }
  try {
    handle_packet(reinterpret_cast<const char*>(bytes), size, sender, arrival_ns);
  } catch (const osc::Exception&) {
    // The scan should have caught it; oscpack is the second line of defence.
    ++counters_.malformed;
    return DatagramOutcome::malformed;
  }
  return DatagramOutcome::decoded;
}

void OscInput::handle_packet(const char* data, std::size_t size, const Sender& sender, std::int64_t t) {
  const osc::ReceivedPacket packet(data, static_cast<osc::osc_bundle_element_size_t>(size));
  if (packet.IsBundle()) {
    ++counters_.bundles;
    const osc::ReceivedBundle bundle(packet);
    for (auto e = bundle.ElementsBegin(); e != bundle.ElementsEnd(); ++e) {
      handle_packet(e->Contents(), static_cast<std::size_t>(e->Size()), sender, t);
    }
    return;
  }
  const osc::ReceivedMessage raw(packet);
  ++counters_.messages;
  Message m;
  m.address = raw.AddressPattern();
  m.tags = raw.TypeTags() ? std::string_view(raw.TypeTags()) : std::string_view();
  if (m.tags.size() > kMaxArguments) {
    ++counters_.unknown;
    return;
  }
  m.args.reserve(m.tags.size());
  for (auto a = raw.ArgumentsBegin(); a != raw.ArgumentsEnd(); ++a) {
    Message::Arg arg{};
    arg.tag = a->TypeTag();
    switch (arg.tag) {
      case 'i': arg.i = a->AsInt32(); break;
      case 'f': arg.f = a->AsFloat(); break;
      case 's': arg.s = a->AsString(); break;
      case 'S': arg.s = a->AsSymbol(); break;
      default: break;  // other types are never part of a dialect we accept
    }
    m.args.push_back(arg);
  }
  handle_message(m, sender, t);
}

void OscInput::handle_message(const Message& m, const Sender& sender, std::int64_t t) {
  const bool control = starts_with(m.address, "/curtain/") && m.address != "/curtain/pointer";
  if (!control && !input_allow_.empty() && !allowed(input_allow_, sender.address)) {
    ++counters_.rejected;
    return;
  }
  bool claimed = false;
  if (starts_with(m.address, "/curtain/")) {
    claimed = handle_curtain(m, sender, t);
  } else if (starts_with(m.address, "/tuio/")) {
    claimed = handle_tuio(m, sender, t);
  } else if (starts_with(m.address, "/bodies/")) {
    claimed = handle_kinectv2(m, sender, t);
  } else {
    claimed = handle_osceleton(m, sender, t) || handle_synapse(m, sender, t);
  }
  if (!claimed) ++counters_.unknown;
}

// A tracked joint with depth (Synapse, OSCeleton, KinectV2-OSC): to the tracker if the
// mapping uses that joint.
void OscInput::observe_joint(Dialect d, const Sender& sender, std::string_view user, std::string_view joint, float x,
                             float y, float depth_m, std::int64_t t) {
  if (!uses_joint(d, joint)) return;
  Observation o;
  o.dialect = d;
  o.sender = sender;
  o.user = user;
  o.joint = joint;
  o.x = x;
  o.y = y;
  o.z = depth_m;
  o.has_depth = true;
  o.time_ns = t;
  tracker_.observe(o);
}

bool OscInput::uses_joint(Dialect d, std::string_view joint) const {
  const auto& joints = def_.mappings[static_cast<std::size_t>(d)].joints;
  return std::find(joints.begin(), joints.end(), joint) != joints.end();
}

// ---- Synapse ------------------------------------------------------------------------

bool OscInput::handle_synapse(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/tracking_skeleton") {
    if (!m.has_tags("i")) return false;
    if (m.args[0].i == 0) tracker_.remove_user(Dialect::synapse, sender, "", t);
    return true;
  }
  const std::string_view path = m.address.substr(1);
  for (std::string_view suffix : {"_pos_screen", "_pos_world", "_pos_body"}) {
    if (!ends_with(path, suffix)) continue;
    const std::string_view joint = path.substr(0, path.size() - suffix.size());
    if (!m.has_tags("fff")) return false;
    if (suffix != "_pos_screen") return true;  // curtain maps the screen coordinates
    const float depth = m.args[2].f * kSynapseDepthToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::synapse, sender, "", depth, t);
    observe_joint(Dialect::synapse, sender, "", joint, m.args[0].f, m.args[1].f, depth, t);
    return true;
  }
  // Hit events ("/righthand ,s up") and tuning echoes are Synapse's, but not ours to use.
  for (std::string_view joint : kSynapseJoints) {
    if (path == joint && m.has_tags("s")) return true;
    if (starts_with(path, joint) && (path.substr(joint.size()) == "_requiredlength" ||
                                     path.substr(joint.size()) == "_pointhistorysize")) {
      return true;
    }
  }
  return false;
}

// ---- OSCeleton ----------------------------------------------------------------------

bool OscInput::handle_osceleton(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/joint") {
    // Sensebloom's ,sifff; look-alikes (Zillode's ,siiffffd) are not this dialect.
    if (!m.has_tags("sifff")) return false;
    const std::string_view joint = m.args[0].s;
    const std::string user = std::to_string(m.args[1].i);
    const float depth = m.args[4].f * kOsceletonDepthToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::osceleton, sender, user, depth, t);
    observe_joint(Dialect::osceleton, sender, user, joint, m.args[2].f, m.args[3].f, depth, t);
    return true;
  }
  if (m.address == "/new_user" || m.address == "/new_skel") return m.has_tags("i");
  if (m.address == "/lost_user") {
    if (!m.has_tags("i")) return false;
    tracker_.remove_user(Dialect::osceleton, sender, std::to_string(m.args[0].i), t);
    return true;
  }
  if (starts_with(m.address, "/user/")) return m.has_tags("fff");
  return false;
}

// ---- TUIO 1.1 -----------------------------------------------------------------------

bool OscInput::handle_tuio(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address != "/tuio/2Dcur" || m.args.empty() || m.args[0].tag != 's') return false;
  const std::uint64_t key = std::uint64_t{sender.address} << 16 | sender.port;
  auto it = tuio_.find(key);
  if (it == tuio_.end()) {
    if (tuio_.size() >= kMaxTuioSenders) {
      auto oldest = std::min_element(tuio_.begin(), tuio_.end(), [](const auto& a, const auto& b) {
        return a.second.last_ns < b.second.last_ns;
      });
      tuio_.erase(oldest);
    }
    it = tuio_.emplace(key, TuioFrame{}).first;
  }
  TuioFrame& frame = it->second;
  frame.last_ns = t;
  const std::string_view command = m.args[0].s;
  if (command == "source") {
    if (!m.has_tags("ss")) return false;
    frame.source = std::string(m.args[1].s.substr(0, 64));
    return true;
  }
  if (command == "alive") {
    if (m.tags.find_first_not_of('i', 1) != std::string_view::npos) return false;
    frame.pending_alive.clear();
    for (std::size_t k = 1; k < m.args.size(); ++k) frame.pending_alive.push_back(m.args[k].i);
    frame.alive_received = true;
    return true;
  }
  if (command == "set") {
    // set s x y X Y m; the velocities and acceleration are not needed.
    if (!starts_with(m.tags, "siff")) return false;
    for (std::size_t k = 4; k < m.args.size(); ++k) {
      if (m.args[k].tag != 'f') return false;
    }
    TuioFrame::Set s{m.args[1].i, m.args[2].f, m.args[3].f};
    // A later set of the same cursor in one frame replaces the earlier one in its place.
    if (auto same = frame.set_index.find(s.id); same != frame.set_index.end()) {
      frame.sets[same->second] = s;
    } else if (frame.sets.size() < kMaxArguments) {
      frame.set_index.emplace(s.id, frame.sets.size());
      frame.sets.push_back(s);
    }
    return true;
  }
  if (command == "fseq") {
    if (!m.has_tags("si")) return false;
    const std::int32_t fseq = m.args[1].i;
    // TuioClient's rule: a frame at or before the current one, and not far behind (a
    // restarted tracker starts again from 0), arrived late and is dropped. -1 is the
    // tracker's "nothing new" and always commits.
    // (The difference in 64 bits: fseq is any int32 a sender likes, and 2^28 - (-2^31)
    // overflowed, as the decode fuzzer found.)
    const bool late = fseq != -1 && frame.committed_once && fseq <= frame.fseq &&
                      std::int64_t{frame.fseq} - fseq <= 100;
    if (late) {
      ++counters_.late_frames;
      frame.sets.clear();
      frame.set_index.clear();
      frame.alive_received = false;
      return true;
    }
    commit_tuio(frame, sender, t);
    if (fseq != -1) {
      frame.fseq = fseq;
      frame.committed_once = true;
    }
    return true;
  }
  return false;
}

void OscInput::commit_tuio(TuioFrame& frame, const Sender& sender, std::int64_t t) {
  auto user_of = [&](std::int32_t id) {
    return frame.source.empty() ? std::to_string(id) : frame.source + "#" + std::to_string(id);
  };
  for (const TuioFrame::Set& s : frame.sets) {
    const std::string user = user_of(s.id);
    Observation o;
    o.dialect = Dialect::tuio;
    o.sender = sender;
    o.user = user;
    o.x = s.x;
    o.y = s.y;
    o.time_ns = t;
    tracker_.observe(o);
  }
  if (frame.alive_received) {
    // No remove message in TUIO: a cursor is gone when its id leaves the alive list.
    // Sorted lookups keep this n log n: a flood of 1,023-id lists used to cost a million
    // comparisons a frame.
    frame.sorted_alive.assign(frame.pending_alive.begin(), frame.pending_alive.end());
    std::sort(frame.sorted_alive.begin(), frame.sorted_alive.end());
    for (std::int32_t id : frame.alive) {
      if (!std::binary_search(frame.sorted_alive.begin(), frame.sorted_alive.end(), id)) {
        tracker_.remove(Dialect::tuio, sender, user_of(id), "", t);
      }
    }
    frame.alive.swap(frame.pending_alive);
  }
  frame.pending_alive.clear();
  frame.sets.clear();
  frame.set_index.clear();
  frame.alive_received = false;
}

// ---- KinectV2-OSC -------------------------------------------------------------------

bool OscInput::handle_kinectv2(const Message& m, const Sender& sender, std::int64_t t) {
  // /bodies/{TrackingId}/joints/{JointType} ,fff[s]  or  /bodies/{id}/hands/{side} ,ss
  const std::string_view rest = m.address.substr(8);
  const auto slash = rest.find('/');
  if (slash == std::string_view::npos || slash == 0) return false;
  const std::string_view body = rest.substr(0, slash);
  const std::string_view tail = rest.substr(slash + 1);
  if (starts_with(tail, "hands/")) return m.has_tags("ss");
  if (!starts_with(tail, "joints/")) return false;
  const std::string_view joint = tail.substr(7);
  if (joint.empty() || joint.find('/') != std::string_view::npos) return false;
  const bool with_state = m.has_tags("fffs");
  if (!m.has_tags("fff") && !with_state) return false;
  if (with_state && m.args[3].s == "NotTracked") return true;
  const float depth = m.args[2].f * kKinectV2DepthToM;
  if (joint == "SpineMid") tracker_.observe_torso(Dialect::kinectv2, sender, body, depth, t);
  observe_joint(Dialect::kinectv2, sender, body, joint, m.args[0].f, m.args[1].f, depth, t);
  return true;
}

// ---- /curtain/* ---------------------------------------------------------------------

bool OscInput::handle_curtain(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/curtain/pointer") {
    const bool with_action = m.has_tags("sffi");
    if (!m.has_tags("sff") && !with_action) return false;
    Observation o;
    o.dialect = Dialect::pointer;
    o.sender = sender;
    o.user = m.args[0].s.substr(0, 64);
    o.x = m.args[1].f;
    o.y = m.args[2].f;
    o.time_ns = t;
    if (with_action) {
      const std::int32_t a = m.args[3].i;
      if (a < 0 || a > 2) return false;
      o.action_given = true;
      o.action = a == 2 ? sim::PointerAction::tear : a == 1 ? sim::PointerAction::influence : sim::PointerAction::none;
    }
    tracker_.observe(o);
    return true;
  }
  ControlRequest r;
  r.sender = sender;
  r.time_ns = t;
  if (m.address == "/curtain/reset" && m.tags.empty()) {
    r.kind = ControlRequest::Kind::reset;
  } else if (m.address == "/curtain/gravity" && m.has_tags("i")) {
    r.kind = ControlRequest::Kind::gravity;
    r.value = m.args[0].i;
  } else if (m.address == "/curtain/status" && m.tags.empty()) {
    r.kind = ControlRequest::Kind::status;
  } else if (m.address == "/curtain/set" && m.has_tags("ss")) {
    r.kind = ControlRequest::Kind::set;
    r.key = std::string(m.args[0].s.substr(0, 128));
    r.text = std::string(m.args[1].s.substr(0, 1024));
  } else {
    return false;
  }
  // Control only from control.allow; anything else is counted and dropped.
  if (!allowed(control_allow_, sender.address)) {
    ++counters_.rejected;
    control_.control_rejected(r);
    return true;
  }
  ++counters_.control;
  control_.control(r);
  return true;
}

std::vector<std::string> OscInput::synapse_joints_in_use() const {
  const MappingDef& m = def_.mappings[static_cast<std::size_t>(Dialect::synapse)];
  if (!m.enabled) return {};
  std::vector<std::string> joints = m.joints;
  if (m.gate == GateMode::torso_distance && std::find(joints.begin(), joints.end(), "torso") == joints.end()) {
    joints.push_back("torso");
  }
  return joints;
}

}  // namespace curtain::input
