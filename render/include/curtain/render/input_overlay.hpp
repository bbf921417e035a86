// What the raw-input overlay ('i', render.raw_overlay) and the calibration screen draw.
// The app fills it from the tracker's reports; render/ knows no dialect, only labels,
// points in world px and text.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace curtain::render {

// One tracked source as the tracker last saw it.
struct InputMarker {
  std::string label;             // e.g. "kinectv2 1 HandRight"
  std::array<float, 2> raw{};    // the raw point under the mapping's ranges (no transform), world px
  bool has_world = false;        // false: the raw point had no world position
  std::array<float, 2> world{};  // after the mapping (transform or ranges), before the filter
  std::string gate;              // the gate's reading against its limits, "" when there is no gate
  std::string reason;            // why the last sample did nothing ("" when it acted)
};

// `curtain calibrate` in a window: the targets, the hands and the hold's progress.
struct CalibrationScreen {
  bool active = false;
  std::vector<std::array<float, 2>> targets;  // world px, in order
  std::size_t taken = 0;                      // targets done; the next one is targets[taken]
  float progress = 0.0f;                      // 0..1 of the current hold
  std::vector<std::array<float, 2>> hands;    // live raw hands, world px under the ranges
  std::string message;                        // one line of instructions
};

struct InputOverlay {
  bool visible = false;  // the raw-input overlay
  std::vector<InputMarker> markers;
  // Shown while the overlay is up and `markers` is empty ("" for "raw input: no sources
  // heard"): the app says where it listens.
  std::string no_sources;
  CalibrationScreen calibration;
};

}  // namespace curtain::render
