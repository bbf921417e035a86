#include "input/defs.hpp"

namespace curtain::input {

const char* dialect_name(Dialect d) {
  switch (d) {
    case Dialect::synapse: return "synapse";
    case Dialect::osceleton: return "osceleton";
    case Dialect::tuio: return "tuio";
    case Dialect::kinectv2: return "kinectv2";
    case Dialect::pointer: return "pointer";
    case Dialect::mouse: return "mouse";
  }
  return "?";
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
    case Dialect::tuio:
      // /tuio/2Dcur: normalised 0..1, y down.
      break;
    case Dialect::kinectv2:
      // Kinect v2 camera space, metres, +Y up: a 2.0 m × 1.5 m box in front of the
      // sensor, from hip height to above the head of a visitor 2-3 m away.
      m.joints = {"HandRight", "HandLeft"};
      m.x_min = -1.0f, m.x_max = 1.0f;
      m.y_min = 0.9f, m.y_max = -0.6f;
      break;
    case Dialect::pointer:
      // /curtain/pointer: normalised 0..1, y down. Senders filter themselves.
      m.filter_min_cutoff_hz = 0.0f;
      m.dead_zone_px = 0.0f;
      break;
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
