#include "curtain/input/osc_decoder.hpp"

#include "osc_message.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include <oscpack/osc/OscException.h>
#include <oscpack/osc/OscReceivedElements.h>

#include "curtain/input/net_address.hpp"
#include "curtain/input/osc_scan.hpp"

namespace curtain::input {

namespace {

constexpr std::size_t kMaxArguments = 1024;  // a TUIO alive list longer than this is a flood

// Depth units of each bridge, to metres (for the gates).
constexpr float kSynapseDepthToM = 0.001f;   // /<joint>_pos_screen z is mm
constexpr float kOsceletonDepthToM = 1.28f;  // z = Z_mm·7.8125/10000
constexpr float kKinectV2DepthToM = 1.0f;    // camera space, metres
constexpr float kMmToM = 0.001f;             // nuitrack, OSCeleton-KinectSDK2, Azure Kinect

constexpr std::array<std::string_view, 16> kSynapseJoints = {
    "righthand", "lefthand", "rightelbow", "leftelbow",    "rightknee",     "leftknee", "rightfoot", "leftfoot",
    "head",      "torso",    "neck",       "leftshoulder", "rightshoulder", "lefthip",  "righthip",  "closesthand"};

// What each address takes, for the refusal's log line and `curtain monitor` ("<address>
// takes <form>"). Numbers may come as i, f, d or h everywhere (osc_message.hpp).
constexpr std::string_view kFormTrackingSkeleton = ",i 1 or 0 (tracked, lost; as i, f, d, h, T or F)";
constexpr std::string_view kFormXyz = "x y z, three numbers (i, f, d or h)";
constexpr std::string_view kFormOrient = ",s joint, user, then 9 numbers (/orient/<joint>/<user>: the 9 numbers)";
constexpr std::string_view kFormJointPath = "x y z or x y, numbers (i, f, d or h), at /joint/<joint>/<user digits>";
constexpr std::string_view kFormJoint =
    ",s joint, user, x y z (OSCeleton), or user, ,s joint, x y z (nuitrack), or ,s joint, x y [z] (ofxSynapse, "
    "OSCeleton -k); numbers as i, f, d or h, a user a whole number";
constexpr std::string_view kFormOfxSynapseWorld = ",s <joint>_pos_world or <joint>_pos_body, then x y z";
constexpr std::string_view kFormUserEvent = "a user, a whole number (i, f, d or h), or nothing (hand mode)";
constexpr std::string_view kFormUserCentre = "x y z, numbers (i, f, d or h), at /user/<digits>";
constexpr std::string_view kFormOsceleton2Joint =
    ",s joint, sensor, body (whole numbers), x y z confidence time (numbers: i, f, d or h)";
constexpr std::string_view kFormOsceleton2Hand =
    "sensor body hand (1 or 2), x y z confidence, state, state confidence, time (numbers: i, f, d or h)";
constexpr std::string_view kFormOsceleton2 = "/osceleton2/joint, hand, face_rotation or face_property";
constexpr std::string_view kFormBodies =
    "x y z [,s state] at /bodies/<id>/joints/<Name>, or ,ss at /bodies/<id>/hands/<side>; numbers as i, f, d or h";
constexpr std::string_view kFormAzure = "x y z, or x y z and a quaternion (7 numbers: i, f, d or h); joint 0 to 31";
constexpr std::string_view kFormMediapipe =
    "a count (whole), then x y z visibility per landmark: 33 for pose, 21 per hand (numbers: i, f, d or h)";
constexpr std::string_view kFormCount = "a whole number (i, f, d or h)";
constexpr std::string_view kFormCentroid = "x y, numbers (i, f, d or h), at /centroid/<digits>";
constexpr std::string_view kFormNumbers = "numbers only (i, f, d or h)";
constexpr std::string_view kFormNimate = "3, 4, 7, 9 or 12 numbers (i, f, d or h)";
constexpr std::string_view kFormPointer = ",s id, x y [action]; x, y as i, f, d or h; action 0, 1 or 2";
constexpr std::string_view kFormReset = "no arguments";
constexpr std::string_view kFormGravity = "one on/off value: T or F, or a number (0 off; i, f, d or h)";
constexpr std::string_view kFormStatus = "no arguments, or the port to reply to (1 to 65535; i, f, d or h)";
constexpr std::string_view kFormSet = ",s key, then the value: a string, a number (i, f, d or h), T or F";
constexpr std::string_view kFormQuality = "a level of sim.ladder (a whole number: i, f, d or h), then a reason (,s)";
constexpr std::string_view kFormControl =
    "nothing: curtain's addresses are /curtain/pointer, /curtain/reset, /curtain/gravity, /curtain/status, "
    "/curtain/set and /curtain/quality";

// /curtain/set's value as the text a config file would hold: the schema then decides, with
// the errors a file gets. A whole float or double is written as an integer, so an integer
// key takes the 5 that osc.js sends as 5.0; any other number in its shortest exact form.
std::string setting_text(const OscArg& a) {
  if (is_string_tag(a.tag)) return std::string(a.s);
  if (is_switch_tag(a.tag)) return a.on ? "true" : "false";
  if (a.tag == 'i') return std::to_string(a.i);
  if (a.tag == 'h') return std::to_string(a.h);
  const double v = a.tag == 'f' ? double{a.f} : a.d;
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
  constexpr double kExactInteger = 9007199254740992.0;  // 2^53
  if (std::trunc(v) == v && std::fabs(v) <= kExactInteger) return std::to_string(static_cast<std::int64_t>(v));
  std::array<char, 32> text{};
  const auto end = a.tag == 'f' ? std::to_chars(text.data(), text.data() + text.size(), a.f).ptr
                                : std::to_chars(text.data(), text.data() + text.size(), a.d).ptr;
  return std::string(text.data(), end);
}

UnrecognisedMessage unrecognised_message(std::optional<Dialect> d, const OscMessageView& m, const Sender& sender,
                                         std::int64_t t) {
  UnrecognisedMessage u;
  u.dialect = d;
  u.address = m.address;
  u.tags = m.tags;
  u.sender = sender;
  u.time_ns = t;
  return u;
}

// Sorted, so a datagram's check costs log n whatever length the list is set to.
std::vector<std::uint32_t> parse_addresses(const std::vector<std::string>& list) {
  std::vector<std::uint32_t> out;
  for (const auto& s : list) {
    if (auto a = parse_ipv4(s)) out.push_back(*a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Each control kind and its address: both directions read this one table.
using ControlKind = ControlRequest::Kind;
constexpr std::array<std::pair<ControlKind, const char*>, 5> kControlAddresses{{
    {ControlKind::reset, "/curtain/reset"},
    {ControlKind::gravity, "/curtain/gravity"},
    {ControlKind::status, "/curtain/status"},
    {ControlKind::set, "/curtain/set"},
    {ControlKind::quality, "/curtain/quality"},
}};
static_assert(kControlAddresses.size() == static_cast<std::size_t>(ControlKind::quality) + 1,
              "every control kind has its address in the table");

std::optional<ControlKind> control_kind(std::string_view address) {
  for (const auto& [kind, a] : kControlAddresses) {
    if (address == a) return kind;
  }
  return std::nullopt;
}

}  // namespace

const char* control_address(ControlRequest::Kind kind) {
  for (const auto& [k, address] : kControlAddresses) {
    if (k == kind) return address;
  }
  return "/curtain/status";  // not reached: the table names every kind
}

std::string counter_name(const UnrecognisedMessage& m) {
  if (m.control) return "osc.unknown_by_dialect.control";
  if (m.dialect) return std::string("osc.unknown_by_dialect.") + dialect_name(*m.dialect);
  return "osc.unknown";
}

OscDecoder::OscDecoder(const InputDef& def, const TrackerContext& context, SourceSink& sources, ControlSink& control)
    : def_(def), context_(context), tracker_(def, context, sources, counters_), control_(control) {
  configure(def, context);
}

void OscDecoder::configure(const InputDef& def, const TrackerContext& context) {
  def_ = def;
  context_ = context;
  tracker_.configure(def, context);
  control_allow_ = parse_addresses(def.control.allow);
  input_allow_ = parse_addresses(def.allow);
  index_mediapipe_joints();
}

bool OscDecoder::allowed(const std::vector<std::uint32_t>& list, std::uint32_t address) const {
  return std::binary_search(list.begin(), list.end(), address);
}

DatagramOutcome OscDecoder::decode(const std::uint8_t* bytes, std::size_t size, const Sender& sender,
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

void OscDecoder::handle_packet(const char* data, std::size_t size, const Sender& sender, std::int64_t t) {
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
    OscArg arg{};
    arg.tag = a->TypeTag();
    switch (arg.tag) {
      case 'i':
        arg.i = a->AsInt32();
        break;
      case 'h':
        arg.h = a->AsInt64();
        break;
      case 'f':
        arg.f = a->AsFloat();
        break;
      case 'd':
        arg.d = a->AsDouble();
        break;
      case 'T':
      case 'F':
        arg.on = arg.tag == 'T';
        break;
      case 's':
        arg.s = a->AsString();
        break;
      case 'S':
        arg.s = a->AsSymbol();
        break;
      default:
        break;  // other types are never part of a form curtain reads
    }
    m.args.push_back(arg);
  }
  handle_message(m, sender, t);
}

void OscDecoder::handle_message(const Message& m, const Sender& sender, std::int64_t t) {
  message_ns_ = t;
  const bool control = m.address.starts_with("/curtain/") && m.address != "/curtain/pointer";
  if (!control && !input_allow_.empty() && !allowed(input_allow_, sender.address)) {
    ++counters_.rejected;
    control_.not_allowed(unrecognised_message(std::nullopt, m, sender, t));
    return;
  }
  bool custom_form = false;  // a custom table's address, in another form
  if (m.address.starts_with("/curtain/")) {
    handle_curtain(m, sender, t);
    return;
  } else if (handle_custom(m, sender, t, custom_form)) {
    return;  // the config's own mappings come first: the user declared them
  } else {
    // Dispatch on the address's first part; each adapter checks the form.
    bool claimed = false;
    if (m.address.starts_with("/tuio/")) {
      claimed = handle_tuio(m, sender, t);
    } else if (m.address.starts_with("/tuio2/")) {
      claimed = handle_tuio2(m, sender, t);
    } else if (m.address.starts_with("/bodies/")) {
      claimed = handle_bodies(m, sender, t);
    } else if (m.address.starts_with("/osceleton2/")) {
      claimed = handle_osceleton2(m, sender, t);
    } else if (m.address.starts_with("/mediapipe/")) {
      claimed = handle_mediapipe(m, sender, t);
    } else if (m.address == "/joint" || m.address == "/orient" || m.address.starts_with("/joint/") ||
               m.address.starts_with("/orient/")) {
      claimed = handle_joint(m, sender, t);
    } else {
      claimed = handle_osceleton(m, sender, t) || handle_kinect2osc(m, sender, t) || handle_synapse(m, sender, t) ||
                handle_nimate(m, sender, t);
    }
    if (claimed) return;
    if (custom_form) {
      wrong_form(Dialect::custom, m, sender, custom_form_text_);
      return;
    }
  }
  ++counters_.unknown;
  control_.unrecognised(unrecognised_message(std::nullopt, m, sender, t));
}

bool OscDecoder::wrong_form(Dialect d, const Message& m, const Sender& sender, std::string_view form) {
  ++counters_.unknown;
  ++counters_.unknown_by_dialect[static_cast<std::size_t>(d)];
  UnrecognisedMessage u = unrecognised_message(d, m, sender, message_ns_);
  u.form = form;
  control_.unrecognised(u);
  return true;
}

bool OscDecoder::wrong_control_form(const Message& m, const Sender& sender, std::string_view form) {
  ++counters_.unknown;
  ++counters_.unknown_control;
  UnrecognisedMessage u = unrecognised_message(std::nullopt, m, sender, message_ns_);
  u.control = true;
  u.form = form;
  control_.unrecognised(u);
  return true;
}

// A point of a built-in dialect, to the tracker if the mapping uses that joint (every
// point of a dialect without joints). depth: the distance from the sensor as sent and in
// metres (for the gates), when the bridge sends one. held: the bridge sends nothing for a source that holds
// still (TUIO).
void OscDecoder::observe_point(Dialect d, const Sender& sender, std::string_view user, std::string_view joint, float x,
                               float y, std::optional<Depth> depth, std::int64_t t, bool held) {
  if (has_joints(d) && !uses_joint(d, joint)) return;
  Observation o;
  o.dialect = d;
  o.sender = sender;
  o.user = user;
  o.joint = joint;
  o.x = x;
  o.y = y;
  o.has_depth = depth.has_value();
  if (depth) {
    o.z = depth->m;
    o.z_sent = depth->sent;
    o.z_unit = depth->unit;
  }
  o.time_ns = t;
  o.held_while_silent = held;
  tracker_.observe(o);
}

bool OscDecoder::uses_joint(Dialect d, std::string_view joint) const {
  if (static_cast<std::size_t>(d) >= def_.mappings.size()) return false;  // custom: its own table's joints
  const auto& joints = def_.mappings[static_cast<std::size_t>(d)].joints;
  return std::find(joints.begin(), joints.end(), joint) != joints.end();
}

// ---- Synapse and ofxSynapse ---------------------------------------------------------
// (ofxSynapse: pierrep/ofxSynapse src/UDPMessenger.cpp, src/JointHitDetector.cpp)

bool OscDecoder::handle_synapse(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/tracking_skeleton") {
    // Synapse and ofxSynapse: 1 when the one user is tracked, 0 when lost.
    if (!m.fits("b")) return wrong_form(Dialect::synapse, m, sender, kFormTrackingSkeleton);
    if (!m.on(0)) {
      tracker_.remove_user(Dialect::synapse, sender, "", t);
      tracker_.remove_user(Dialect::ofxsynapse, sender, "", t);
    }
    return true;
  }
  const std::string_view path = m.address.substr(1);
  for (std::string_view suffix : {"_pos_screen", "_pos_world", "_pos_body"}) {
    if (!path.ends_with(suffix)) continue;
    const std::string_view joint = path.substr(0, path.size() - suffix.size());
    if (!m.fits("nnn")) return wrong_form(Dialect::synapse, m, sender, kFormXyz);
    if (suffix != "_pos_screen") return true;  // curtain maps the screen coordinates
    const float depth = m.real(2) * kSynapseDepthToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::synapse, sender, "", depth, t);
    observe_point(Dialect::synapse, sender, "", joint, m.real(0), m.real(1), Depth{m.real(2), depth, "mm"}, t);
    return true;
  }
  // Tuning echoes of Synapse and ofxSynapse ("/righthand_requiredlength ,f",
  // "/rightHand_pointhistorysize ,i") and Synapse's hit events ("/righthand ,s up") are
  // theirs, but not ours to use.
  if (path.ends_with("_requiredlength") || path.ends_with("_pointhistorysize")) return true;
  for (std::string_view joint : kSynapseJoints) {
    if (path == joint && m.fits("s")) return true;
  }
  return false;
}

// ---- /joint: OSCeleton (and -k), nuitrack, ofxSynapse ---------------------------------
// (Sensebloom/OSCeleton src/OSCeleton.cpp: jointPos, genOscMsg, genQCMsg, sendOSC;
// gogo2/nuitrack-osceleton src/OSCSender.cpp: processSkeleton)

const char* OscDecoder::osceleton_point(float& x, float& y, float& z_m, bool has_z) const {
  const MappingDef& map = def_.mappings[static_cast<std::size_t>(Dialect::osceleton)];
  // OSCeleton's z is oz + mz·Z·7.8125/10000 (Z in mm); undo -mz and -oz first.
  const float z = has_z ? (z_m - map.z_offset) / map.z_multiplier : 0.0f;
  // Normalised z reaches 7.8125 at 10 m; raw mm (-xr) is beyond 8 for anyone 8 mm away.
  const bool raw = map.coordinates == OsceletonCoordinates::raw_mm ||
                   (map.coordinates == OsceletonCoordinates::automatic && has_z && z > 8.0f);
  if (raw) {
    // -xr sends OpenNI's mm (X right, Y up, Z away) without -m/-o: back to OSCeleton's
    // own normalisation, so one calibration fits both modes.
    x = (1280.0f - x) / 2560.0f;
    y = (960.0f - y) / 1920.0f;
    z_m = has_z ? z_m * kMmToM : 0.0f;
    return "mm";
  }
  z_m = z * kOsceletonDepthToM;
  return "normalised";
}

bool OscDecoder::handle_joint(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address.starts_with("/orient")) {
    // OSCeleton -xt orientation matrices: /orient ,si + 9 f, /orient/<name>/<id> ,9 f.
    const bool ok = m.address == "/orient" ? m.fits_then("sk", 'n') && m.args.size() == 11
                                           : m.fits_then("", 'n') && m.args.size() == 9;
    return ok ? true : wrong_form(Dialect::osceleton, m, sender, kFormOrient);
  }
  if (m.address.starts_with("/joint/")) {
    // OSCeleton -q (Quartz Composer): /joint/<name>/<user> ,fff, or ,ff with -k.
    const std::string_view rest = m.address.substr(7);
    const auto slash = rest.find('/');
    if (slash == std::string_view::npos || slash == 0 || !all_digits(rest.substr(slash + 1))) {
      return wrong_form(Dialect::osceleton, m, sender, kFormJointPath);
    }
    const std::string_view joint = rest.substr(0, slash);
    const std::string_view user = rest.substr(slash + 1);
    if (m.fits("nnn")) {
      float x = m.real(0), y = m.real(1), z = m.real(2);
      const char* unit = osceleton_point(x, y, z, true);
      if (joint == "torso") tracker_.observe_torso(Dialect::osceleton, sender, user, z, t);
      observe_point(Dialect::osceleton, sender, user, joint, x, y, Depth{m.real(2), z, unit}, t);
      return true;
    }
    if (m.fits("nn")) {
      float x = m.real(0), y = m.real(1), z = 0.0f;
      osceleton_point(x, y, z, false);
      observe_point(Dialect::osceleton, sender, user, joint, x, y, std::nullopt, t);
      return true;
    }
    return wrong_form(Dialect::osceleton, m, sender, kFormJointPath);
  }
  // /joint: the bridges differ by where the string is and how many numbers follow
  // (docs/bridges.md, "Numbers as sent"), never by a number's type.
  if (m.fits("sknnn")) {
    // Sensebloom OSCeleton: joint, user, x, y, z (hand mode -n too, as user 0's l_hand).
    const std::string_view joint = m.args[0].s;
    const std::string user = std::to_string(m.int32(1));
    float x = m.real(2), y = m.real(3), z = m.real(4);
    const char* unit = osceleton_point(x, y, z, true);
    if (joint == "torso") tracker_.observe_torso(Dialect::osceleton, sender, user, z, t);
    observe_point(Dialect::osceleton, sender, user, joint, x, y, Depth{m.real(4), z, unit}, t);
    return true;
  }
  if (m.fits("ksnnn")) {
    // nuitrack-osceleton: user first, then the joint; Nuitrack's projective x, y (0..1)
    // and z in mm.
    const std::string user = std::to_string(m.int32(0));
    const std::string_view joint = m.args[1].s;
    const float depth = m.real(4) * kMmToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::nuitrack, sender, user, depth, t);
    observe_point(Dialect::nuitrack, sender, user, joint, m.real(2), m.real(3), Depth{m.real(4), depth, "mm"}, t);
    return true;
  }
  if (m.fits("snn")) {
    // Two bridges send /joint ,sff: ofxSynapse with camel-case names ("rightHand") in
    // screen px, and OSCeleton -k with its own lower-case names ("r_hand") normalised.
    const std::string_view joint = m.args[0].s;
    const bool camel = std::any_of(joint.begin(), joint.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (camel) {
      observe_point(Dialect::ofxsynapse, sender, "", joint, m.real(1), m.real(2), std::nullopt, t);
    } else {
      float x = m.real(1), y = m.real(2), z = 0.0f;
      osceleton_point(x, y, z, false);
      observe_point(Dialect::osceleton, sender, "", joint, x, y, std::nullopt, t);
    }
    return true;
  }
  if (m.fits("snnn")) {
    // ofxSynapse's world and body positions ("rightHand_pos_world"), on request only.
    if (m.args[0].s.ends_with("_pos_world") || m.args[0].s.ends_with("_pos_body")) return true;
    return wrong_form(Dialect::ofxsynapse, m, sender, kFormOfxSynapseWorld);
  }
  return wrong_form(Dialect::osceleton, m, sender, kFormJoint);
}

// OSCeleton's user events and centroids (nuitrack-osceleton sends the same events).
bool OscDecoder::handle_osceleton(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/new_user" || m.address == "/new_skel") {
    // ,i; hand mode (-n) sends /new_user without an argument.
    return m.fits("k") || (m.address == "/new_user" && m.args.empty())
               ? true
               : wrong_form(Dialect::osceleton, m, sender, kFormUserEvent);
  }
  if (m.address == "/lost_user") {
    if (m.fits("k")) {
      const std::string user = std::to_string(m.int32(0));
      tracker_.remove_user(Dialect::osceleton, sender, user, t);
      tracker_.remove_user(Dialect::nuitrack, sender, user, t);
      return true;
    }
    if (m.args.empty()) {
      // Hand mode (-n): the one hand, sent as user 0, is lost.
      tracker_.remove_user(Dialect::osceleton, sender, "0", t);
      return true;
    }
    return wrong_form(Dialect::osceleton, m, sender, kFormUserEvent);
  }
  if (m.address.starts_with("/user/")) {
    // The centre of mass of a user not yet skeleton-tracked.
    return m.fits("nnn") && all_digits(m.address.substr(6))
               ? true
               : wrong_form(Dialect::osceleton, m, sender, kFormUserCentre);
  }
  return false;
}

// ---- OSCeleton-KinectSDK2 -----------------------------------------------------------
// (Zillode/OSCeleton-KinectSDK2 TrackingInformation.cs: SendJointMessage, SendHandStateMessage)

namespace {

// A joint the Kinect tracks or infers; a NaN or infinite confidence is no confidence.
bool confident(float confidence) { return std::isfinite(confidence) && confidence >= 0.25f; }

}  // namespace

bool OscDecoder::handle_osceleton2(const Message& m, const Sender& sender, std::int64_t t) {
  // Kinect v2 camera space × 1000 (mm) with Y negated (down); user = sensor.body slot.
  if (m.address == "/osceleton2/joint") {
    if (!m.fits("skknnnnn")) return wrong_form(Dialect::osceleton2, m, sender, kFormOsceleton2Joint);
    // Confidence: 1 tracked, 0.5 inferred, 0.1 not tracked (a guess we do not follow).
    if (!confident(m.real(6))) return true;
    const std::string_view joint = m.args[0].s;
    const std::string user = std::to_string(m.int32(1)) + "." + std::to_string(m.int32(2));
    const float depth = m.real(5) * kMmToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::osceleton2, sender, user, depth, t);
    observe_point(Dialect::osceleton2, sender, user, joint, m.real(3), m.real(4), Depth{m.real(5), depth, "mm"}, t);
    return true;
  }
  if (m.address == "/osceleton2/hand") {
    // sensor, user, hand (1 left, 2 right), x, y, z, confidence, state, its confidence,
    // time: the hands alone (handsOnly) as joints "hand_left" and "hand_right".
    if (!m.fits("kkknnnnknn") || (m.int32(2) != 1 && m.int32(2) != 2)) {
      return wrong_form(Dialect::osceleton2, m, sender, kFormOsceleton2Hand);
    }
    if (!confident(m.real(6))) return true;
    const std::string user = std::to_string(m.int32(0)) + "." + std::to_string(m.int32(1));
    observe_point(Dialect::osceleton2, sender, user, m.int32(2) == 1 ? "hand_left" : "hand_right", m.real(3), m.real(4),
                  Depth{m.real(5), m.real(5) * kMmToM, "mm"}, t);
    return true;
  }
  if (m.address == "/osceleton2/face_rotation" || m.address == "/osceleton2/face_property") return true;
  return wrong_form(Dialect::osceleton2, m, sender, kFormOsceleton2);
}

// ---- /bodies/: KinectV2-OSC and azure-kinect-osc --------------------------------------
// (microcosm/KinectV2-OSC Model/Network/MessageBuilder.cs; adenprince/azure-kinect-osc
// AzureKinectOSC/Program.cs: SendBodyData)

namespace {

// Azure Kinect Body Tracking SDK's joint ids (k4abt_joint_id_t), which azure-kinect-osc
// sends as numbers.
constexpr std::array<std::string_view, 32> kAzureJoints = {
    "PELVIS",      "SPINE_NAVEL", "SPINE_CHEST",   "NECK",        "CLAVICLE_LEFT",  "SHOULDER_LEFT",  "ELBOW_LEFT",
    "WRIST_LEFT",  "HAND_LEFT",   "HANDTIP_LEFT",  "THUMB_LEFT",  "CLAVICLE_RIGHT", "SHOULDER_RIGHT", "ELBOW_RIGHT",
    "WRIST_RIGHT", "HAND_RIGHT",  "HANDTIP_RIGHT", "THUMB_RIGHT", "HIP_LEFT",       "KNEE_LEFT",      "ANKLE_LEFT",
    "FOOT_LEFT",   "HIP_RIGHT",   "KNEE_RIGHT",    "ANKLE_RIGHT", "FOOT_RIGHT",     "HEAD",           "NOSE",
    "EYE_LEFT",    "EAR_LEFT",    "EYE_RIGHT",     "EAR_RIGHT"};

}  // namespace

bool OscDecoder::handle_bodies(const Message& m, const Sender& sender, std::int64_t t) {
  // /bodies/{id}/joints/{joint} ,fff[s]  or  /bodies/{id}/hands/{side} ,ss
  const std::string_view rest = m.address.substr(8);
  const auto slash = rest.find('/');
  if (slash == std::string_view::npos || slash == 0) return wrong_form(Dialect::kinectv2, m, sender, kFormBodies);
  const std::string_view body = rest.substr(0, std::min(slash, kMaxNameBytes));
  const std::string_view tail = rest.substr(slash + 1);
  if (tail.starts_with("hands/")) return m.fits("ss") ? true : wrong_form(Dialect::kinectv2, m, sender, kFormBodies);
  if (!tail.starts_with("joints/")) return wrong_form(Dialect::kinectv2, m, sender, kFormBodies);
  const std::string_view joint = tail.substr(7);
  if (joint.empty() || joint.find('/') != std::string_view::npos) {
    return wrong_form(Dialect::kinectv2, m, sender, kFormBodies);
  }
  if (all_digits(joint)) {
    // azure-kinect-osc: the joint's SDK id, mm in the depth camera's frame (Y down);
    // 7 floats with --send-joint-orientation (the quaternion after the position).
    const int id = std::stoi(std::string(joint));
    if (!(m.fits("nnn") || m.fits("nnnnnnn")) || id >= static_cast<int>(kAzureJoints.size())) {
      return wrong_form(Dialect::azure, m, sender, kFormAzure);
    }
    const std::string_view name = kAzureJoints[static_cast<std::size_t>(id)];
    const float depth = m.real(2) * kMmToM;
    if (name == torso_joint(Dialect::azure)) tracker_.observe_torso(Dialect::azure, sender, body, depth, t);
    observe_point(Dialect::azure, sender, body, name, m.real(0), m.real(1), Depth{m.real(2), depth, "mm"}, t);
    return true;
  }
  const bool with_state = m.fits("nnns");
  if (!m.fits("nnn") && !with_state) return wrong_form(Dialect::kinectv2, m, sender, kFormBodies);
  if (with_state && m.args[3].s == "NotTracked") return true;
  const float depth = m.real(2) * kKinectV2DepthToM;
  if (joint == "SpineMid") tracker_.observe_torso(Dialect::kinectv2, sender, body, depth, t);
  observe_point(Dialect::kinectv2, sender, body, joint, m.real(0), m.real(1), Depth{m.real(2), depth, "m"}, t);
  return true;
}

// ---- mediapipe-osc ------------------------------------------------------------------
// (cansik/mediapipe-osc pose.py, hands.py)

namespace {

// MediaPipe's landmark names (PoseLandmark, HandLandmark), lower case.
constexpr std::array<std::string_view, 33> kPoseLandmarks = {
    "nose",        "left_eye_inner",  "left_eye",        "left_eye_outer", "right_eye_inner",
    "right_eye",   "right_eye_outer", "left_ear",        "right_ear",      "mouth_left",
    "mouth_right", "left_shoulder",   "right_shoulder",  "left_elbow",     "right_elbow",
    "left_wrist",  "right_wrist",     "left_pinky",      "right_pinky",    "left_index",
    "right_index", "left_thumb",      "right_thumb",     "left_hip",       "right_hip",
    "left_knee",   "right_knee",      "left_ankle",      "right_ankle",    "left_heel",
    "right_heel",  "left_foot_index", "right_foot_index"};
constexpr std::array<std::string_view, 21> kHandLandmarks = {"wrist",
                                                             "thumb_cmc",
                                                             "thumb_mcp",
                                                             "thumb_ip",
                                                             "thumb_tip",
                                                             "index_finger_mcp",
                                                             "index_finger_pip",
                                                             "index_finger_dip",
                                                             "index_finger_tip",
                                                             "middle_finger_mcp",
                                                             "middle_finger_pip",
                                                             "middle_finger_dip",
                                                             "middle_finger_tip",
                                                             "ring_finger_mcp",
                                                             "ring_finger_pip",
                                                             "ring_finger_dip",
                                                             "ring_finger_tip",
                                                             "pinky_mcp",
                                                             "pinky_pip",
                                                             "pinky_dip",
                                                             "pinky_tip"};
constexpr int kMaxMediapipeHands = 8;
constexpr float kMinVisibility = 0.5f;  // a pose landmark MediaPipe only guesses

// A NaN or infinite visibility is not a visible landmark.
bool visible(float visibility) { return std::isfinite(visibility) && visibility >= kMinVisibility; }

}  // namespace

void OscDecoder::index_mediapipe_joints() {
  mediapipe_pose_joints_.clear();
  mediapipe_hand_joints_.clear();
  for (const std::string& joint : def_.mappings[static_cast<std::size_t>(Dialect::mediapipe)].joints) {
    if (const auto it = std::find(kPoseLandmarks.begin(), kPoseLandmarks.end(), joint); it != kPoseLandmarks.end()) {
      mediapipe_pose_joints_.push_back({*it, static_cast<std::size_t>(it - kPoseLandmarks.begin())});
    }
    if (const auto it = std::find(kHandLandmarks.begin(), kHandLandmarks.end(), joint); it != kHandLandmarks.end()) {
      mediapipe_hand_joints_.push_back({*it, static_cast<std::size_t>(it - kHandLandmarks.begin())});
    }
  }
}

bool OscDecoder::handle_mediapipe(const Message& m, const Sender& sender, std::int64_t t) {
  // ,i then x, y, z, visibility per landmark; x and y 0..1 of the mirrored image, y down.
  const bool pose = m.address == "/mediapipe/pose";
  const bool hands = m.address == "/mediapipe/hands";
  if (!pose && !hands) return m.fits_then("k", 'n') ? true : wrong_form(Dialect::mediapipe, m, sender, kFormMediapipe);
  if (!m.fits_then("k", 'n')) return wrong_form(Dialect::mediapipe, m, sender, kFormMediapipe);
  const std::int32_t count = m.int32(0);
  const std::size_t per = (pose ? kPoseLandmarks.size() : kHandLandmarks.size()) * 4;
  const std::int32_t most = pose ? 1 : kMaxMediapipeHands;
  if (count < 0 || count > most || m.args.size() != 1 + per * static_cast<std::size_t>(count)) {
    return wrong_form(Dialect::mediapipe, m, sender, kFormMediapipe);
  }
  for (std::int32_t k = 0; k < count; ++k) {
    const std::string user = pose ? "pose" : "hand" + std::to_string(k);
    for (const auto& [joint, index] : pose ? mediapipe_pose_joints_ : mediapipe_hand_joints_) {
      const std::size_t at = 1 + per * static_cast<std::size_t>(k) + 4 * index;
      if (pose && !visible(m.real(at + 3))) continue;
      observe_point(Dialect::mediapipe, sender, user, joint, m.real(at), m.real(at + 1), std::nullopt, t);
    }
  }
  // Nothing detected is `,i 0`; fewer hands than before end the others.
  if (pose && count == 0) tracker_.remove_user(Dialect::mediapipe, sender, "pose", t);
  if (hands) {
    for (int k = count; k < kMaxMediapipeHands; ++k) {
      tracker_.remove_user(Dialect::mediapipe, sender, "hand" + std::to_string(k), t);
    }
  }
  return true;
}

// ---- Kinect2OSC ---------------------------------------------------------------------
// (szymonkaliski/Kinect2OSC src/ofApp.cpp: update)

bool OscDecoder::handle_kinect2osc(const Message& m, const Sender& sender, std::int64_t t) {
  const std::uint64_t key = std::uint64_t{sender.address} << 16 | sender.port;
  if (m.address == "/count") {
    // The number of blobs in this bundle: centroids from the last one beyond it ended.
    if (!m.fits("k")) return wrong_form(Dialect::kinect2osc, m, sender, kFormCount);
    const int count = std::max(0, m.int32(0));
    if (auto it = kinect2osc_blobs_.find(key); it != kinect2osc_blobs_.end()) {
      std::set<std::int32_t>& seen = it->second;
      const auto ended = seen.lower_bound(count);
      for (auto k = ended; k != seen.end(); ++k)
        tracker_.remove_user(Dialect::kinect2osc, sender, std::to_string(*k), t);
      seen.erase(ended, seen.end());
    } else if (kinect2osc_blobs_.size() < 64) {
      kinect2osc_blobs_.emplace(key, std::set<std::int32_t>{});
    }
    return true;
  }
  if (m.address.starts_with("/centroid/")) {
    // A blob's centroid, 0..1 of the depth image; its index is its identity.
    const std::string_view index = m.address.substr(10);
    if (!m.fits("nn") || !all_digits(index)) return wrong_form(Dialect::kinect2osc, m, sender, kFormCentroid);
    if (auto it = kinect2osc_blobs_.find(key);
        it != kinect2osc_blobs_.end() && it->second.size() < static_cast<std::size_t>(def_.max_sources)) {
      it->second.insert(std::stoi(std::string(index)));
    }
    observe_point(Dialect::kinect2osc, sender, index, "", m.real(0), m.real(1), std::nullopt, t);
    return true;
  }
  if (m.address.starts_with("/blob/") || m.address == "/flow/" || m.address == "/flow") {
    // Contours and optical flow points: Kinect2OSC's, not used.
    return m.fits_then("", 'n') ? true : wrong_form(Dialect::kinect2osc, m, sender, kFormNumbers);
  }
  return false;
}

// ---- NI mate ------------------------------------------------------------------------
// (closed source: Delicode's documentation of its skeleton output formats and its own
// receivers, Delicode/NI-mate-plugins)

namespace {

// NI mate's skeleton joints (its "Basic" output names each address after the joint).
constexpr std::array<std::string_view, 15> kNimateJoints = {
    "Head",      "Neck",      "Torso",    "Right_Shoulder", "Left_Shoulder", "Right_Elbow", "Left_Elbow", "Right_Hand",
    "Left_Hand", "Right_Hip", "Left_Hip", "Right_Knee",     "Left_Knee",     "Right_Foot",  "Left_Foot"};

bool same_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x >= 'A' && x <= 'Z' ? x + 32 : x) == (y >= 'A' && y <= 'Z' ? y + 32 : y);
         });
}

}  // namespace

bool OscDecoder::handle_nimate(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/NI_mate_sync") return true;  // the end of a frame ("Sync frames")
  // /Right_Hand, /Right_Hand_2 (user 2), or the lower-case /skeleton_right_hand form.
  std::string_view name = m.address.substr(1);
  if (name.starts_with("skeleton_")) name = name.substr(9);
  std::string_view user;
  const auto last = name.rfind('_');
  if (last != std::string_view::npos && all_digits(name.substr(last + 1))) {
    user = name.substr(last + 1);
    name = name.substr(0, last);
  }
  const auto joint = std::find_if(kNimateJoints.begin(), kNimateJoints.end(),
                                  [&](std::string_view j) { return same_ignoring_case(j, name); });
  if (joint == kNimateJoints.end()) return false;
  // 3 floats: position; 7: position and quaternion; 12: position and matrix; 4 and 9
  // (orientation only) carry no position.
  const std::size_t floats = m.args.size();
  if (!m.fits_then("", 'n') || (floats != 3 && floats != 4 && floats != 7 && floats != 9 && floats != 12)) {
    return wrong_form(Dialect::nimate, m, sender, kFormNimate);
  }
  if (floats == 4 || floats == 9) return true;
  // Metres, Y up; the depth is the distance along z, whichever way NI mate points it.
  const float depth = std::fabs(m.real(2));
  if (*joint == torso_joint(Dialect::nimate)) tracker_.observe_torso(Dialect::nimate, sender, user, depth, t);
  observe_point(Dialect::nimate, sender, user, *joint, m.real(0), m.real(1), Depth{m.real(2), depth, "m"}, t);
  return true;
}

// ---- /curtain/* ---------------------------------------------------------------------

bool OscDecoder::handle_curtain(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/curtain/pointer") {
    const bool with_action = m.fits("snnk");
    if (!m.fits("snn") && !with_action) return wrong_form(Dialect::pointer, m, sender, kFormPointer);
    Observation o;
    o.dialect = Dialect::pointer;
    o.sender = sender;
    o.user = m.args[0].s.substr(0, kMaxNameBytes);
    o.x = m.real(1);
    o.y = m.real(2);
    o.time_ns = t;
    if (with_action) {
      const std::int32_t a = m.int32(3);
      if (a < 0 || a > 2) return wrong_form(Dialect::pointer, m, sender, kFormPointer);
      o.action_given = true;
      o.action = a == 2 ? sim::PointerAction::tear : a == 1 ? sim::PointerAction::influence : sim::PointerAction::none;
    }
    tracker_.observe(o);
    return true;
  }
  ControlRequest r;
  r.sender = sender;
  r.time_ns = t;
  const std::optional<ControlKind> kind = control_kind(m.address);
  if (!kind) return wrong_control_form(m, sender, kFormControl);
  r.kind = *kind;
  switch (*kind) {
    case ControlKind::reset:
      if (!m.args.empty()) return wrong_control_form(m, sender, kFormReset);
      break;
    case ControlKind::gravity:
      if (!m.fits("b")) return wrong_control_form(m, sender, kFormGravity);
      r.value = m.on(0) ? 1 : 0;
      break;
    case ControlKind::status:
      if (m.fits("k") && m.int32(0) >= 1 && m.int32(0) <= 65535) {
        r.reply_port = static_cast<std::uint16_t>(m.int32(0));
      } else if (!m.args.empty()) {
        return wrong_control_form(m, sender, kFormStatus);
      }
      break;
    case ControlKind::set: {
      if (!m.fits("sv")) return wrong_control_form(m, sender, kFormSet);
      const std::string value = setting_text(m.args[1]);
      r.too_long =
          m.args[0].s.size() > ControlRequest::kMaxSetKeyBytes || value.size() > ControlRequest::kMaxSetValueBytes;
      r.key = std::string(m.args[0].s.substr(0, ControlRequest::kMaxSetKeyBytes));
      if (!r.too_long) r.text = value;
      break;
    }
    case ControlKind::quality:
      if (!m.fits("k") && !m.fits("ks")) return wrong_control_form(m, sender, kFormQuality);
      r.value = m.int32(0);
      if (m.args.size() > 1) r.text = std::string(m.args[1].s.substr(0, ControlRequest::kMaxSetValueBytes));
      break;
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

std::vector<std::string> OscDecoder::synapse_joints_in_use() const {
  const MappingDef& m = def_.mappings[static_cast<std::size_t>(Dialect::synapse)];
  if (!m.enabled) return {};
  std::vector<std::string> joints = m.joints;
  if (m.gate == GateMode::torso_distance && std::find(joints.begin(), joints.end(), "torso") == joints.end()) {
    joints.push_back("torso");
  }
  return joints;
}

}  // namespace curtain::input
