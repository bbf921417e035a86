// Emulators of the bridges curtain reads: each builds one frame's datagrams the way that
// bridge's own source builds them (the repository and file are cited at each function;
// the code is ours). A frame carries two hands: the right one at (u, v) and the left one
// still at (0.3, 0.55), both 0..1 across the tracked area (v down) at `depth_m` from the
// sensor, so with curtain's default mapping for the dialect the right hand lands at
// (640 u, 480 v) in the default world.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace curtain::testing {

using Datagram = std::vector<std::uint8_t>;

struct BridgeFrame {
  int index = 0;   // frame number from 0 (fseq, frame ids, time stamps)
  float u = 0.5f;  // right hand, 0..1 across the tracked area
  float v = 0.4f;
  float depth_m = 2.0f;
};

struct BridgeEmulator {
  std::string name;     // e.g. "osceleton-k"
  std::string dialect;  // the dialect curtain counts it under (state file names)
  int hands = 2;        // sources curtain should see
  // The datagrams of one frame.
  std::vector<Datagram> (*frame)(const BridgeFrame& f);
};

// One TuioServer 2Dcur bundle (mkalten/TUIO11_CPP TUIO/TuioServer.cpp, commitFrame):
// source, the alive list, a set for each cursor that moved this frame (and for none that
// did not), fseq. A frame in which nothing moves is not sent at all.
struct TuioCursorSet {
  std::int32_t id;
  float x, y;
};
Datagram tuio_cursors(const std::vector<std::int32_t>& alive, const std::vector<TuioCursorSet>& sets,
                      std::int32_t fseq);

// For test names and messages.
inline void PrintTo(const BridgeEmulator& e, std::ostream* os) { *os << e.name; }

// Every emulated bridge; tests/input/bridges_test.cpp and tests/e2e/bridges_e2e_test.cpp
// run each of them.
const std::vector<BridgeEmulator>& bridge_emulators();
const BridgeEmulator& bridge_emulator(const std::string& name);

}  // namespace curtain::testing
