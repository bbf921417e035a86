#include "curtain/input/input_def.hpp"

namespace curtain::input {

const char* dialect_name(Dialect d) {
  switch (d) {
    case Dialect::synapse:
      return "synapse";
    case Dialect::osceleton:
      return "osceleton";
    case Dialect::nuitrack:
      return "nuitrack";
    case Dialect::osceleton2:
      return "osceleton2";
    case Dialect::kinectv2:
      return "kinectv2";
    case Dialect::azure:
      return "azure";
    case Dialect::tuio:
      return "tuio";
    case Dialect::tuio2:
      return "tuio2";
    case Dialect::mediapipe:
      return "mediapipe";
    case Dialect::ofxsynapse:
      return "ofxsynapse";
    case Dialect::kinect2osc:
      return "kinect2osc";
    case Dialect::nimate:
      return "nimate";
    case Dialect::pointer:
      return "pointer";
    case Dialect::custom:
      return "custom";
    case Dialect::mouse:
      return "mouse";
  }
  return "?";
}

bool has_joints(Dialect d) { return d != Dialect::pointer && d != Dialect::kinect2osc && d != Dialect::mouse; }

bool has_gate(Dialect d) {
  switch (d) {
    case Dialect::synapse:
    case Dialect::osceleton:
    case Dialect::nuitrack:
    case Dialect::osceleton2:
    case Dialect::kinectv2:
    case Dialect::azure:
    case Dialect::nimate:
    case Dialect::custom:  // with z_arg
      return true;
    default:
      return false;
  }
}

const char* torso_joint(Dialect d) {
  switch (d) {
    case Dialect::synapse:
    case Dialect::osceleton:
    case Dialect::nuitrack:
    case Dialect::osceleton2:
      return "torso";
    case Dialect::kinectv2:
      return "SpineMid";
    case Dialect::azure:
      return "SPINE_CHEST";
    case Dialect::nimate:
      return "Torso";
    default:
      return "";
  }
}

const char* coordinate_unit(Dialect d) {
  switch (d) {
    case Dialect::synapse:
      return "depth-image px";
    case Dialect::ofxsynapse:
      return "screen px";
    case Dialect::kinectv2:
    case Dialect::nimate:
      return "m";
    case Dialect::osceleton2:
    case Dialect::azure:
      return "mm";
    case Dialect::custom:
      return "the bridge's";
    default:
      return "normalised";
  }
}

namespace {

MappingDef default_mapping(Dialect d) {
  MappingDef m;
  switch (d) {
    case Dialect::synapse:
      // /<joint>_pos_screen: pixels of the 640×480 depth image.
      m.joints = {"righthand", "lefthand"};
      m.x_min = 0.0f, m.x_max = 640.0f;
      m.y_min = 0.0f, m.y_max = 480.0f;
      break;
    case Dialect::osceleton:
      // Sensebloom OSCeleton: x and y already normalised 0..1, y down, x mirrored.
      m.joints = {"r_hand", "l_hand"};
      break;
    case Dialect::nuitrack:
      // Nuitrack's projective coordinates: 0..1 of the depth image, y down.
      m.joints = {"r_hand", "l_hand"};
      break;
    case Dialect::osceleton2:
      // Kinect v2 camera space in mm with Y negated (down): the KinectV2-OSC box below.
      m.joints = {"r_hand", "l_hand"};
      m.x_min = -1000.0f, m.x_max = 1000.0f;
      m.y_min = -900.0f, m.y_max = 600.0f;
      break;
    case Dialect::kinectv2:
      // Kinect v2 camera space, metres, +Y up: a 2.0 m × 1.5 m box in front of the
      // sensor, from hip height to above the head of a visitor 2-3 m away.
      m.joints = {"HandRight", "HandLeft"};
      m.x_min = -1.0f, m.x_max = 1.0f;
      m.y_min = 0.9f, m.y_max = -0.6f;
      break;
    case Dialect::azure:
      // Azure Kinect depth-camera space, mm, Y down: the same 2.0 m × 1.5 m box.
      m.joints = {"HAND_RIGHT", "HAND_LEFT"};
      m.x_min = -1000.0f, m.x_max = 1000.0f;
      m.y_min = -900.0f, m.y_max = 600.0f;
      break;
    case Dialect::tuio:
      // Normalised 0..1, y down; every profile's entries are pointers.
      m.joints = {"2Dcur", "2Dobj", "2Dblb"};
      m.timeout_ns = MappingDef::kHeldCursorBackstopNs;
      break;
    case Dialect::tuio2:
      m.joints = {"ptr", "tok", "bnd"};
      m.timeout_ns = MappingDef::kHeldCursorBackstopNs;
      break;
    case Dialect::mediapipe:
      // Normalised 0..1 of the (mirrored) camera image, y down: the pose's wrists and
      // each hand's index finger tip.
      m.joints = {"right_wrist", "left_wrist", "index_finger_tip"};
      break;
    case Dialect::ofxsynapse:
      // Screen px of the 1920×1080 output ofxSynapse scales to.
      m.joints = {"rightHand", "leftHand"};
      m.x_min = 0.0f, m.x_max = 1920.0f;
      m.y_min = 0.0f, m.y_max = 1080.0f;
      break;
    case Dialect::kinect2osc:
      // Blob centroids, 0..1 of the depth image, y down.
      break;
    case Dialect::nimate:
      // Metres, Y up, like the Kinect's camera space.
      m.joints = {"Right_Hand", "Left_Hand"};
      m.x_min = -1.0f, m.x_max = 1.0f;
      m.y_min = 0.9f, m.y_max = -0.6f;
      break;
    case Dialect::pointer:
      // /curtain/pointer: normalised 0..1, y down. Senders filter themselves.
      m.filter_min_cutoff_hz = 0.0f;
      m.dead_zone_px = 0.0f;
      break;
    case Dialect::custom:
    case Dialect::mouse:
      break;
  }
  return m;
}

}  // namespace

std::array<MappingDef, kOscDialects.size()> default_mappings() {
  std::array<MappingDef, kOscDialects.size()> mappings;
  for (const Dialect d : kOscDialects) mappings[static_cast<std::size_t>(d)] = default_mapping(d);
  return mappings;
}

}  // namespace curtain::input
