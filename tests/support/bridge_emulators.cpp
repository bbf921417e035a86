#include "tests/support/bridge_emulators.hpp"

#include <array>
#include <stdexcept>
#include <string_view>

#include <oscpack/osc/OscOutboundPacketStream.h>

namespace curtain::testing {

namespace {

constexpr float kLeftU = 0.3f, kLeftV = 0.55f;

// oscpack writes the bytes (a library we did not write, as the bridges use liblo, Rug.Osc,
// Ventuz.OSC, python-osc or ofxOsc).
template <class Write>
Datagram packet(Write&& write) {
  std::vector<char> buffer(16384);
  osc::OutboundPacketStream p(buffer.data(), buffer.size());
  write(p);
  return Datagram(reinterpret_cast<const std::uint8_t*>(p.Data()),
                  reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size());
}

struct Hand {
  const char* side;  // "right" or "left"
  float u, v;
};
std::array<Hand, 2> hands_of(const BridgeFrame& f) { return {{{"right", f.u, f.v}, {"left", kLeftU, kLeftV}}}; }

// ---- Sensebloom/OSCeleton src/OSCeleton.cpp ----------------------------------------
// jointPos(): x = (1280 - X)/2560, y = (960 - Y)/1920, z = Z·7.8125/10000 from OpenNI's mm
// (X right, Y up); -xr sends X, Y, Z as they are. sendOSC(): one bundle per user per frame.
struct OpenNiPoint {
  float x_mm, y_mm, z_mm;
};
OpenNiPoint openni_of(float u, float v, float depth_m) {
  return {1280.0f - 2560.0f * u, 960.0f - 1920.0f * v, depth_m * 1000.0f};
}
float norm_z(float z_mm) { return z_mm * 7.8125f / 10000.0f; }

// -k (kitchen/Animata): /joint ,sff name x y, no user, no events.
std::vector<Datagram> osceleton_k(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    for (const Hand& h : hands_of(f)) {
      p << osc::BeginMessage("/joint") << (h.side[0] == 'r' ? "r_hand" : "l_hand") << h.u << h.v << osc::EndMessage;
    }
    p << osc::EndBundle;
  })};
}

// -q (Quartz Composer): /joint/<name>/<user> ,fff.
std::vector<Datagram> osceleton_q(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    for (const Hand& h : hands_of(f)) {
      const std::string address = std::string("/joint/") + (h.side[0] == 'r' ? "r_hand" : "l_hand") + "/1";
      p << osc::BeginMessage(address.c_str()) << h.u << h.v << norm_z(f.depth_m * 1000.0f) << osc::EndMessage;
    }
    p << osc::BeginMessage("/joint/torso/1") << 0.4f << 0.5f << norm_z((f.depth_m + 0.4f) * 1000.0f) << osc::EndMessage;
    p << osc::EndBundle;
  })};
}

// -xr: /joint ,sifff with OpenNI's raw mm; /new_user ,i before the first frame.
std::vector<Datagram> osceleton_raw(const BridgeFrame& f) {
  std::vector<Datagram> out;
  if (f.index == 0)
    out.push_back(packet(
        [](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/new_user") << osc::int32{1} << osc::EndMessage; }));
  out.push_back(packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    for (const Hand& h : hands_of(f)) {
      const OpenNiPoint q = openni_of(h.u, h.v, f.depth_m);
      p << osc::BeginMessage("/joint") << (h.side[0] == 'r' ? "r_hand" : "l_hand") << osc::int32{1} << q.x_mm << q.y_mm
        << q.z_mm << osc::EndMessage;
    }
    p << osc::EndBundle;
  }));
  return out;
}

// -n (hand tracking): /new_user without arguments (new_hand), then the one hand as
// "l_hand" of user 0 (the global userID is never set in hand mode).
std::vector<Datagram> osceleton_hand_mode(const BridgeFrame& f) {
  std::vector<Datagram> out;
  if (f.index == 0)
    out.push_back(packet([](osc::OutboundPacketStream& p) { p << osc::BeginMessage("/new_user") << osc::EndMessage; }));
  out.push_back(packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/joint") << "l_hand" << osc::int32{0} << f.u << f.v
      << norm_z(f.depth_m * 1000.0f) << osc::EndMessage << osc::EndBundle;
  }));
  return out;
}

// ---- gogo2/nuitrack-osceleton src/OSCSender.cpp (processSkeleton) -----------------
// /joint ,isfff: the user first, then the joint, then Nuitrack's projective x, y (0..1)
// and z (mm); one bundle per skeleton.
std::vector<Datagram> nuitrack(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate;
    for (const Hand& h : hands_of(f)) {
      p << osc::BeginMessage("/joint") << osc::int32{3} << (h.side[0] == 'r' ? "r_hand" : "l_hand") << h.u << h.v
        << f.depth_m * 1000.0f << osc::EndMessage;
    }
    p << osc::BeginMessage("/joint") << osc::int32{3} << "torso" << 0.4f << 0.5f << (f.depth_m + 0.4f) * 1000.0f
      << osc::EndMessage;
    p << osc::EndBundle;
  })};
}

// ---- Zillode/OSCeleton-KinectSDK2 TrackingInformation.cs (SendJointMessage) ---------
// /osceleton2/joint ,siiffffd: joint, sensor 0, body slot, x·1000, -y·1000, z·1000 (Kinect
// v2 camera space in mm, Y negated), confidence, time in ms; every message alone.
std::vector<Datagram> osceleton2(const BridgeFrame& f) {
  std::vector<Datagram> out;
  for (const Hand& h : hands_of(f)) {
    out.push_back(packet([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/osceleton2/joint") << (h.side[0] == 'r' ? "r_hand" : "l_hand") << osc::int32{0}
        << osc::int32{2} << -1000.0f + 2000.0f * h.u << -900.0f + 1500.0f * h.v << f.depth_m * 1000.0f << 1.0f
        << 1.7e12 + 33.0 * f.index << osc::EndMessage;
    }));
  }
  return out;
}

// ---- adenprince/azure-kinect-osc AzureKinectOSC/Program.cs (SendBodyData) -------------
// /bodies/<index in frame>/joints/<0..31> ,fff: every joint of every body, each alone, in
// mm in the depth camera's frame (Y down). 15 is HAND_RIGHT, 8 HAND_LEFT, 2 SPINE_CHEST.
std::vector<Datagram> azure(const BridgeFrame& f) {
  std::vector<Datagram> out;
  for (int joint = 0; joint < 32; ++joint) {
    float u = 0.5f, v = 0.5f, depth = f.depth_m + 0.4f;
    if (joint == 15) u = f.u, v = f.v, depth = f.depth_m;
    if (joint == 8) u = kLeftU, v = kLeftV, depth = f.depth_m;
    const std::string address = "/bodies/0/joints/" + std::to_string(joint);
    out.push_back(packet([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage(address.c_str()) << -1000.0f + 2000.0f * u << -900.0f + 1500.0f * v << depth * 1000.0f
        << osc::EndMessage;
    }));
  }
  return out;
}

// ---- cansik/mediapipe-osc pose.py, hands.py (send_pose, send_hands) -------------------
// One message per camera frame: ,i presence (pose) or hand count, then x, y, z and
// visibility of each landmark (33 for the pose, 21 per hand), 0..1 of the mirrored image.
std::vector<Datagram> mediapipe_pose(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/mediapipe/pose") << osc::int32{1};
    for (int k = 0; k < 33; ++k) {
      float u = 0.5f, v = 0.5f;
      if (k == 16) u = f.u, v = f.v;        // right_wrist
      if (k == 15) u = kLeftU, v = kLeftV;  // left_wrist
      p << u << v << -0.1f << 0.95f;
    }
    p << osc::EndMessage;
  })};
}

std::vector<Datagram> mediapipe_hands(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/mediapipe/hands") << osc::int32{2};
    for (const Hand& h : hands_of(f)) {
      for (int k = 0; k < 21; ++k) {
        const float d = k == 8 ? 0.0f : 0.02f;  // 8: index_finger_tip
        p << h.u + d << h.v + d << 0.0f << 0.0f;
      }
    }
    p << osc::EndMessage;
  })};
}

// ---- pierrep/ofxSynapse src/JointHitDetector.cpp, UDPMessenger.cpp -------------------
// /joint ,sff camel-case name and screen px of a 1920×1080 output, every message alone;
// /tracking_skeleton ,i 1 when the user is found.
std::vector<Datagram> ofxsynapse(const BridgeFrame& f) {
  std::vector<Datagram> out;
  if (f.index == 0)
    out.push_back(packet([](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/tracking_skeleton") << osc::int32{1} << osc::EndMessage;
    }));
  for (const Hand& h : hands_of(f)) {
    out.push_back(packet([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage("/joint") << (h.side[0] == 'r' ? "rightHand" : "leftHand") << 1920.0f * h.u
        << 1080.0f * h.v << osc::EndMessage;
    }));
  }
  return out;
}

// ---- szymonkaliski/Kinect2OSC src/ofApp.cpp (update) ----------------------------------
// One bundle per send: /count ,i n, then for each blob /centroid/<i> ,ff (0..1 of the depth
// image) and /blob/<i> with its contour's points.
std::vector<Datagram> kinect2osc(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/count") << osc::int32{2} << osc::EndMessage;
    int i = 0;
    for (const Hand& h : hands_of(f)) {
      const std::string centroid = "/centroid/" + std::to_string(i), blob = "/blob/" + std::to_string(i);
      p << osc::BeginMessage(centroid.c_str()) << h.u << h.v << osc::EndMessage;
      p << osc::BeginMessage(blob.c_str()) << h.u - 0.05f << h.v << h.u + 0.05f << h.v << h.u << h.v + 0.1f
        << osc::EndMessage;
      ++i;
    }
    p << osc::EndBundle;
  })};
}

// ---- Delicode NI mate (its "Basic" skeleton output and "Sync frames", per Delicode's
// documentation and receivers, e.g. Delicode/NI-mate-plugins Unity NImateReceiver.cs) -----
// One message per joint named after it, 3 floats in metres (Y up), then /NI_mate_sync.
std::vector<Datagram> nimate(const BridgeFrame& f) {
  std::vector<Datagram> out;
  auto joint = [&](const char* name, float u, float v, float depth) {
    out.push_back(packet([&](osc::OutboundPacketStream& p) {
      p << osc::BeginMessage(name) << -1.0f + 2.0f * u << 0.9f - 1.5f * v << -depth << osc::EndMessage;
    }));
  };
  joint("/Right_Hand", f.u, f.v, f.depth_m);
  joint("/Left_Hand", kLeftU, kLeftV, f.depth_m);
  joint("/Torso", 0.4f, 0.5f, f.depth_m + 0.4f);
  out.push_back(packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginMessage("/NI_mate_sync") << static_cast<float>(f.index) << osc::EndMessage;
  }));
  return out;
}

// ---- mkalten/TUIO11_CPP TUIO/TuioServer.cpp (commitFrame) ------------------------------
// One bundle per profile: source, alive (every session id), set (only what changed this
// frame), fseq. A frame too big for the packet is split into bundles that each repeat
// source and the full alive list and end with the same fseq.
template <class Set>
Datagram tuio_bundle(const char* profile, const std::vector<std::int32_t>& alive, std::int32_t fseq, Set&& sets) {
  return packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage(profile) << "source"
      << "emulator@127.0.0.1" << osc::EndMessage;
    p << osc::BeginMessage(profile) << "alive";
    for (std::int32_t id : alive) p << id;
    p << osc::EndMessage;
    sets(p);
    p << osc::BeginMessage(profile) << "fseq" << fseq << osc::EndMessage << osc::EndBundle;
  });
}

// reacTIVision's fiducials: set ,siiffffffff s_id class x y a X Y A m r.
std::vector<Datagram> tuio_objects(const BridgeFrame& f) {
  return {tuio_bundle("/tuio/2Dobj", {11, 12}, f.index, [&](osc::OutboundPacketStream& p) {
    std::int32_t id = 11;
    for (const Hand& h : hands_of(f)) {
      p << osc::BeginMessage("/tuio/2Dobj") << "set" << id << osc::int32{id + 100} << h.u << h.v << 0.5f << 0.0f << 0.0f
        << 0.0f << 0.0f << 0.0f << osc::EndMessage;
      ++id;
    }
  })};
}

// Blobs: set ,sifffffffffff s_id x y a w h f X Y A m r. The left blob is still, so after
// the first frame only the right one gets a set.
std::vector<Datagram> tuio_blobs(const BridgeFrame& f) {
  return {tuio_bundle("/tuio/2Dblb", {21, 22}, f.index, [&](osc::OutboundPacketStream& p) {
    std::int32_t id = 21;
    for (const Hand& h : hands_of(f)) {
      if (id == 22 && f.index > 0) break;
      p << osc::BeginMessage("/tuio/2Dblb") << "set" << id << h.u << h.v << 0.0f << 0.1f << 0.2f << 0.02f << 0.0f
        << 0.0f << 0.0f << 0.0f << 0.0f << osc::EndMessage;
      ++id;
    }
  })};
}

// Thirty fingers on a table, too many for one 1,500-byte packet to a LAN host: the frame
// is three bundles with the same fseq, ten sets each. Cursor 1 follows the right hand,
// cursor 2 the left; the others hold still and, after the first frame, get no set.
std::vector<Datagram> tuio_split(const BridgeFrame& f) {
  std::vector<std::int32_t> alive;
  for (std::int32_t id = 1; id <= 30; ++id) alive.push_back(id);
  std::vector<Datagram> out;
  for (int part = 0; part < 3; ++part) {
    out.push_back(tuio_bundle("/tuio/2Dcur", alive, f.index, [&](osc::OutboundPacketStream& p) {
      for (std::int32_t id = 1 + part * 10; id <= 10 + part * 10; ++id) {
        if (id > 2 && f.index > 0) continue;
        const float u = id == 1 ? f.u : id == 2 ? kLeftU : 0.03f * static_cast<float>(id);
        const float v = id == 1 ? f.v : id == 2 ? kLeftV : 0.8f;
        p << osc::BeginMessage("/tuio/2Dcur") << "set" << id << u << v << 0.0f << 0.0f << 0.0f << osc::EndMessage;
      }
    }));
  }
  return out;
}

// ---- mkalten/TUIO20_CPP TUIO2/TuioServer.cpp (startTuioBundle, addPointerMessage,
// sendTuioBundle) --------------------------------------------------------------------
// One bundle per frame: /tuio2/frm ,itis (frame id, time, dimension w<<16|h, source),
// /tuio2/ptr ,iiifffffffffff per pointer, /tuio2/alv with every session id.
std::vector<Datagram> tuio2(const BridgeFrame& f) {
  return {packet([&](osc::OutboundPacketStream& p) {
    p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio2/frm") << osc::int32{f.index + 1}
      << osc::TimeTag(static_cast<std::uint64_t>(f.index) << 27) << osc::int32{(640 << 16) | 480} << "t2sim"
      << osc::EndMessage;
    std::int32_t id = 31;
    for (const Hand& h : hands_of(f)) {
      p << osc::BeginMessage("/tuio2/ptr") << id << osc::int32{0} << osc::int32{id - 31} << h.u << h.v << 0.0f << 0.0f
        << 0.01f << 1.0f << 0.0f << 0.0f << 0.0f << 0.0f << 0.0f << osc::EndMessage;
      ++id;
    }
    p << osc::BeginMessage("/tuio2/alv") << osc::int32{31} << osc::int32{32} << osc::EndMessage << osc::EndBundle;
  })};
}

}  // namespace

const std::vector<BridgeEmulator>& bridge_emulators() {
  static const std::vector<BridgeEmulator> all = {
      {"osceleton-k", "osceleton", 2, osceleton_k},
      {"osceleton-q", "osceleton", 2, osceleton_q},
      {"osceleton-xr", "osceleton", 2, osceleton_raw},
      {"osceleton-n", "osceleton", 1, osceleton_hand_mode},
      {"nuitrack", "nuitrack", 2, nuitrack},
      {"osceleton2", "osceleton2", 2, osceleton2},
      {"azure", "azure", 2, azure},
      {"mediapipe-pose", "mediapipe", 2, mediapipe_pose},
      {"mediapipe-hands", "mediapipe", 2, mediapipe_hands},
      {"ofxsynapse", "ofxsynapse", 2, ofxsynapse},
      {"kinect2osc", "kinect2osc", 2, kinect2osc},
      {"nimate", "nimate", 2, nimate},
      {"tuio-2dobj", "tuio", 2, tuio_objects},
      {"tuio-2dblb", "tuio", 2, tuio_blobs},
      {"tuio-split", "tuio", 30, tuio_split},
      {"tuio2", "tuio2", 2, tuio2},
  };
  return all;
}

const BridgeEmulator& bridge_emulator(const std::string& name) {
  for (const BridgeEmulator& e : bridge_emulators()) {
    if (e.name == name) return e;
  }
  throw std::invalid_argument("no bridge emulator named " + name);
}

Datagram tuio_cursors(const std::vector<std::int32_t>& alive, const std::vector<TuioCursorSet>& sets,
                      std::int32_t fseq) {
  return tuio_bundle("/tuio/2Dcur", alive, fseq, [&](osc::OutboundPacketStream& p) {
    for (const TuioCursorSet& c : sets) {
      p << osc::BeginMessage("/tuio/2Dcur") << "set" << c.id << c.x << c.y << 0.0f << 0.0f << 0.0f << osc::EndMessage;
    }
  });
}

}  // namespace curtain::testing
