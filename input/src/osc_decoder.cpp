#include "curtain/input/osc_decoder.hpp"

#include "osc_message.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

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

// Sorted, so a datagram's check costs log n whatever length the list is set to.
std::vector<std::uint32_t> parse_addresses(const std::vector<std::string>& list) {
  std::vector<std::uint32_t> out;
  for (const auto& s : list) {
    if (auto a = parse_ipv4(s)) out.push_back(*a);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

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
      case 'f':
        arg.f = a->AsFloat();
        break;
      case 'd':
        arg.f = static_cast<float>(a->AsDouble());
        break;
      case 's':
        arg.s = a->AsString();
        break;
      case 'S':
        arg.s = a->AsSymbol();
        break;
      default:
        break;  // other types are never part of a dialect we accept
    }
    m.args.push_back(arg);
  }
  handle_message(m, sender, t);
}

void OscDecoder::handle_message(const Message& m, const Sender& sender, std::int64_t t) {
  const bool control = m.address.starts_with("/curtain/") && m.address != "/curtain/pointer";
  if (!control && !input_allow_.empty() && !allowed(input_allow_, sender.address)) {
    ++counters_.rejected;
    control_.not_allowed(UnrecognisedMessage{std::nullopt, m.address, m.tags, sender});
    return;
  }
  bool custom_form = false;  // a custom table's address, in another form
  if (m.address.starts_with("/curtain/")) {
    if (handle_curtain(m, sender, t)) return;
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
      wrong_form(Dialect::custom, m, sender);
      return;
    }
  }
  ++counters_.unknown;
  control_.unrecognised(UnrecognisedMessage{std::nullopt, m.address, m.tags, sender});
}

bool OscDecoder::wrong_form(Dialect d, const Message& m, const Sender& sender) {
  ++counters_.unknown;
  ++counters_.unknown_by_dialect[static_cast<std::size_t>(d)];
  control_.unrecognised(UnrecognisedMessage{d, m.address, m.tags, sender});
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
    if (!m.has_tags("i")) return wrong_form(Dialect::synapse, m, sender);
    if (m.args[0].i == 0) {
      tracker_.remove_user(Dialect::synapse, sender, "", t);
      tracker_.remove_user(Dialect::ofxsynapse, sender, "", t);
    }
    return true;
  }
  const std::string_view path = m.address.substr(1);
  for (std::string_view suffix : {"_pos_screen", "_pos_world", "_pos_body"}) {
    if (!path.ends_with(suffix)) continue;
    const std::string_view joint = path.substr(0, path.size() - suffix.size());
    if (!m.has_tags("fff")) return wrong_form(Dialect::synapse, m, sender);
    if (suffix != "_pos_screen") return true;  // curtain maps the screen coordinates
    const float depth = m.args[2].f * kSynapseDepthToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::synapse, sender, "", depth, t);
    observe_point(Dialect::synapse, sender, "", joint, m.args[0].f, m.args[1].f, Depth{m.args[2].f, depth, "mm"}, t);
    return true;
  }
  // Tuning echoes of Synapse and ofxSynapse ("/righthand_requiredlength ,f",
  // "/rightHand_pointhistorysize ,i") and Synapse's hit events ("/righthand ,s up") are
  // theirs, but not ours to use.
  if (path.ends_with("_requiredlength") || path.ends_with("_pointhistorysize")) return true;
  for (std::string_view joint : kSynapseJoints) {
    if (path == joint && m.has_tags("s")) return true;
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
    const bool ok = m.address == "/orient" ? m.tags_are("si", 'f') && m.tags.size() == 11
                                           : m.tags_are("", 'f') && m.tags.size() == 9;
    return ok ? true : wrong_form(Dialect::osceleton, m, sender);
  }
  if (m.address.starts_with("/joint/")) {
    // OSCeleton -q (Quartz Composer): /joint/<name>/<user> ,fff, or ,ff with -k.
    const std::string_view rest = m.address.substr(7);
    const auto slash = rest.find('/');
    if (slash == std::string_view::npos || slash == 0 || !all_digits(rest.substr(slash + 1))) {
      return wrong_form(Dialect::osceleton, m, sender);
    }
    const std::string_view joint = rest.substr(0, slash);
    const std::string_view user = rest.substr(slash + 1);
    if (m.has_tags("fff")) {
      float x = m.args[0].f, y = m.args[1].f, z = m.args[2].f;
      const char* unit = osceleton_point(x, y, z, true);
      if (joint == "torso") tracker_.observe_torso(Dialect::osceleton, sender, user, z, t);
      observe_point(Dialect::osceleton, sender, user, joint, x, y, Depth{m.args[2].f, z, unit}, t);
      return true;
    }
    if (m.has_tags("ff")) {
      float x = m.args[0].f, y = m.args[1].f, z = 0.0f;
      osceleton_point(x, y, z, false);
      observe_point(Dialect::osceleton, sender, user, joint, x, y, std::nullopt, t);
      return true;
    }
    return wrong_form(Dialect::osceleton, m, sender);
  }
  // /joint
  if (m.has_tags("sifff")) {
    // Sensebloom OSCeleton: joint, user, x, y, z (hand mode -n too, as user 0's l_hand).
    const std::string_view joint = m.args[0].s;
    const std::string user = std::to_string(m.args[1].i);
    float x = m.args[2].f, y = m.args[3].f, z = m.args[4].f;
    const char* unit = osceleton_point(x, y, z, true);
    if (joint == "torso") tracker_.observe_torso(Dialect::osceleton, sender, user, z, t);
    observe_point(Dialect::osceleton, sender, user, joint, x, y, Depth{m.args[4].f, z, unit}, t);
    return true;
  }
  if (m.has_tags("isfff")) {
    // nuitrack-osceleton: user first, then the joint; Nuitrack's projective x, y (0..1)
    // and z in mm.
    const std::string user = std::to_string(m.args[0].i);
    const std::string_view joint = m.args[1].s;
    const float depth = m.args[4].f * kMmToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::nuitrack, sender, user, depth, t);
    observe_point(Dialect::nuitrack, sender, user, joint, m.args[2].f, m.args[3].f, Depth{m.args[4].f, depth, "mm"}, t);
    return true;
  }
  if (m.has_tags("sff")) {
    // Two bridges send /joint ,sff: ofxSynapse with camel-case names ("rightHand") in
    // screen px, and OSCeleton -k with its own lower-case names ("r_hand") normalised.
    const std::string_view joint = m.args[0].s;
    const bool camel = std::any_of(joint.begin(), joint.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (camel) {
      observe_point(Dialect::ofxsynapse, sender, "", joint, m.args[1].f, m.args[2].f, std::nullopt, t);
    } else {
      float x = m.args[1].f, y = m.args[2].f, z = 0.0f;
      osceleton_point(x, y, z, false);
      observe_point(Dialect::osceleton, sender, "", joint, x, y, std::nullopt, t);
    }
    return true;
  }
  if (m.has_tags("sfff")) {
    // ofxSynapse's world and body positions ("rightHand_pos_world"), on request only.
    if (m.args[0].s.ends_with("_pos_world") || m.args[0].s.ends_with("_pos_body")) return true;
    return wrong_form(Dialect::ofxsynapse, m, sender);
  }
  return wrong_form(Dialect::osceleton, m, sender);
}

// OSCeleton's user events and centroids (nuitrack-osceleton sends the same events).
bool OscDecoder::handle_osceleton(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/new_user" || m.address == "/new_skel") {
    // ,i; hand mode (-n) sends /new_user without an argument.
    return m.has_tags("i") || (m.address == "/new_user" && m.tags.empty()) ? true
                                                                           : wrong_form(Dialect::osceleton, m, sender);
  }
  if (m.address == "/lost_user") {
    if (m.has_tags("i")) {
      const std::string user = std::to_string(m.args[0].i);
      tracker_.remove_user(Dialect::osceleton, sender, user, t);
      tracker_.remove_user(Dialect::nuitrack, sender, user, t);
      return true;
    }
    if (m.tags.empty()) {
      // Hand mode (-n): the one hand, sent as user 0, is lost.
      tracker_.remove_user(Dialect::osceleton, sender, "0", t);
      return true;
    }
    return wrong_form(Dialect::osceleton, m, sender);
  }
  if (m.address.starts_with("/user/")) {
    // The centre of mass of a user not yet skeleton-tracked.
    return m.has_tags("fff") && all_digits(m.address.substr(6)) ? true : wrong_form(Dialect::osceleton, m, sender);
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
    if (!m.has_tags("siiffffd")) return wrong_form(Dialect::osceleton2, m, sender);
    // Confidence: 1 tracked, 0.5 inferred, 0.1 not tracked (a guess we do not follow).
    if (!confident(m.args[6].f)) return true;
    const std::string_view joint = m.args[0].s;
    const std::string user = std::to_string(m.args[1].i) + "." + std::to_string(m.args[2].i);
    const float depth = m.args[5].f * kMmToM;
    if (joint == "torso") tracker_.observe_torso(Dialect::osceleton2, sender, user, depth, t);
    observe_point(Dialect::osceleton2, sender, user, joint, m.args[3].f, m.args[4].f, Depth{m.args[5].f, depth, "mm"},
                  t);
    return true;
  }
  if (m.address == "/osceleton2/hand") {
    // sensor, user, hand (1 left, 2 right), x, y, z, confidence, state, its confidence,
    // time: the hands alone (handsOnly) as joints "hand_left" and "hand_right".
    if (!m.has_tags("iiiffffifd") || (m.args[2].i != 1 && m.args[2].i != 2)) {
      return wrong_form(Dialect::osceleton2, m, sender);
    }
    if (!confident(m.args[6].f)) return true;
    const std::string user = std::to_string(m.args[0].i) + "." + std::to_string(m.args[1].i);
    observe_point(Dialect::osceleton2, sender, user, m.args[2].i == 1 ? "hand_left" : "hand_right", m.args[3].f,
                  m.args[4].f, Depth{m.args[5].f, m.args[5].f * kMmToM, "mm"}, t);
    return true;
  }
  if (m.address == "/osceleton2/face_rotation" || m.address == "/osceleton2/face_property") return true;
  return wrong_form(Dialect::osceleton2, m, sender);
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
  if (slash == std::string_view::npos || slash == 0) return wrong_form(Dialect::kinectv2, m, sender);
  const std::string_view body = rest.substr(0, std::min(slash, kMaxNameBytes));
  const std::string_view tail = rest.substr(slash + 1);
  if (tail.starts_with("hands/")) return m.has_tags("ss") ? true : wrong_form(Dialect::kinectv2, m, sender);
  if (!tail.starts_with("joints/")) return wrong_form(Dialect::kinectv2, m, sender);
  const std::string_view joint = tail.substr(7);
  if (joint.empty() || joint.find('/') != std::string_view::npos) return wrong_form(Dialect::kinectv2, m, sender);
  if (all_digits(joint)) {
    // azure-kinect-osc: the joint's SDK id, mm in the depth camera's frame (Y down);
    // 7 floats with --send-joint-orientation (the quaternion after the position).
    const int id = std::stoi(std::string(joint));
    if (!(m.has_tags("fff") || m.has_tags("fffffff")) || id >= static_cast<int>(kAzureJoints.size())) {
      return wrong_form(Dialect::azure, m, sender);
    }
    const std::string_view name = kAzureJoints[static_cast<std::size_t>(id)];
    const float depth = m.args[2].f * kMmToM;
    if (name == torso_joint(Dialect::azure)) tracker_.observe_torso(Dialect::azure, sender, body, depth, t);
    observe_point(Dialect::azure, sender, body, name, m.args[0].f, m.args[1].f, Depth{m.args[2].f, depth, "mm"}, t);
    return true;
  }
  const bool with_state = m.has_tags("fffs");
  if (!m.has_tags("fff") && !with_state) return wrong_form(Dialect::kinectv2, m, sender);
  if (with_state && m.args[3].s == "NotTracked") return true;
  const float depth = m.args[2].f * kKinectV2DepthToM;
  if (joint == "SpineMid") tracker_.observe_torso(Dialect::kinectv2, sender, body, depth, t);
  observe_point(Dialect::kinectv2, sender, body, joint, m.args[0].f, m.args[1].f, Depth{m.args[2].f, depth, "m"}, t);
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
  if (!pose && !hands) return m.tags_are("i", 'f') ? true : wrong_form(Dialect::mediapipe, m, sender);
  if (!m.tags_are("i", 'f')) return wrong_form(Dialect::mediapipe, m, sender);
  const std::int32_t count = m.args[0].i;
  const std::size_t per = (pose ? kPoseLandmarks.size() : kHandLandmarks.size()) * 4;
  const std::int32_t most = pose ? 1 : kMaxMediapipeHands;
  if (count < 0 || count > most || m.args.size() != 1 + per * static_cast<std::size_t>(count)) {
    return wrong_form(Dialect::mediapipe, m, sender);
  }
  for (std::int32_t k = 0; k < count; ++k) {
    const std::string user = pose ? "pose" : "hand" + std::to_string(k);
    for (const auto& [joint, index] : pose ? mediapipe_pose_joints_ : mediapipe_hand_joints_) {
      const std::size_t at = 1 + per * static_cast<std::size_t>(k) + 4 * index;
      if (pose && !visible(m.args[at + 3].f)) continue;
      observe_point(Dialect::mediapipe, sender, user, joint, m.args[at].f, m.args[at + 1].f, std::nullopt, t);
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
    if (!m.has_tags("i")) return wrong_form(Dialect::kinect2osc, m, sender);
    const int count = std::max(0, m.args[0].i);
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
    if (!m.has_tags("ff") || !all_digits(index)) return wrong_form(Dialect::kinect2osc, m, sender);
    if (auto it = kinect2osc_blobs_.find(key);
        it != kinect2osc_blobs_.end() && it->second.size() < static_cast<std::size_t>(def_.max_sources)) {
      it->second.insert(std::stoi(std::string(index)));
    }
    observe_point(Dialect::kinect2osc, sender, index, "", m.args[0].f, m.args[1].f, std::nullopt, t);
    return true;
  }
  if (m.address.starts_with("/blob/") || m.address == "/flow/" || m.address == "/flow") {
    // Contours and optical flow points: Kinect2OSC's, not used.
    return m.tags_are("", 'f') ? true : wrong_form(Dialect::kinect2osc, m, sender);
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
  const std::size_t floats = m.tags.size();
  if (!m.tags_are("", 'f') || (floats != 3 && floats != 4 && floats != 7 && floats != 9 && floats != 12)) {
    return wrong_form(Dialect::nimate, m, sender);
  }
  if (floats == 4 || floats == 9) return true;
  // Metres, Y up; the depth is the distance along z, whichever way NI mate points it.
  const float depth = std::fabs(m.args[2].f);
  if (*joint == torso_joint(Dialect::nimate)) tracker_.observe_torso(Dialect::nimate, sender, user, depth, t);
  observe_point(Dialect::nimate, sender, user, *joint, m.args[0].f, m.args[1].f, Depth{m.args[2].f, depth, "m"}, t);
  return true;
}

// ---- /curtain/* ---------------------------------------------------------------------

bool OscDecoder::handle_curtain(const Message& m, const Sender& sender, std::int64_t t) {
  if (m.address == "/curtain/pointer") {
    const bool with_action = m.has_tags("sffi");
    if (!m.has_tags("sff") && !with_action) return wrong_form(Dialect::pointer, m, sender);
    Observation o;
    o.dialect = Dialect::pointer;
    o.sender = sender;
    o.user = m.args[0].s.substr(0, kMaxNameBytes);
    o.x = m.args[1].f;
    o.y = m.args[2].f;
    o.time_ns = t;
    if (with_action) {
      const std::int32_t a = m.args[3].i;
      if (a < 0 || a > 2) return wrong_form(Dialect::pointer, m, sender);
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
    r.too_long =
        m.args[0].s.size() > ControlRequest::kMaxSetKeyBytes || m.args[1].s.size() > ControlRequest::kMaxSetValueBytes;
    r.key = std::string(m.args[0].s.substr(0, ControlRequest::kMaxSetKeyBytes));
    if (!r.too_long) r.text = std::string(m.args[1].s);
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
