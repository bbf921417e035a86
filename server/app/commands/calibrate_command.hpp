// `curtain calibrate`: fits mapping.<dialect>.transform from four (or nine) targets a
// technician holds a hand on, and writes it into the config with its comments kept.
//
//   curtain calibrate --dialect D [--config F] [--set K=V]... [--out F.toml] [--headless]
//                     [--session F.pcap] [--timeout-s S] [--points 4|9] [--still-px P]
//                     [--hold-s S] [--screenshot F.png]
//
// Live, it listens like `run` (osc.bind, osc.ports, input.allow) and shows the targets in
// a window (or says in the log which one to hold); --session fits from a recording
// instead, as fast as it reads. Exit 0 when a transform was written, 1 when no fit was
// made (timeout, stopped, the points give no unique map, the file cannot be written),
// 2 on bad usage or a bad config. docs/calibration.md walks through it.
#pragma once

#include <string>
#include <vector>

namespace curtain::util {
class Logger;
class SignalWatch;
}  // namespace curtain::util

namespace curtain::app {

struct CalibrateOptions {
  std::string dialect;      // a built-in dialect's name, or custom.<name>
  std::string config_path;  // read, and written when there is no --out
  std::vector<std::string> sets;
  std::string out_path;  // where the transform goes (created, or edited in place)
  bool headless = false;
  std::string session;       // fit from this recording instead of live input
  double timeout_s = 120.0;  // give up after this long (wall time live, session time from a recording)
  int points = 4;            // 4: the corners; 9: a 3 x 3 grid, fitted by least squares
  double still_px = 12.0;    // how far a held hand may wander, world px (through the ranges)
  double hold_s = 1.0;       // how long a hand holds still on a target
  std::string screenshot;    // with a window: the last frame as PNG at exit
};

int run_calibrate(const CalibrateOptions& options, util::Logger& log, util::SignalWatch& signals);

}  // namespace curtain::app
