// Test streams for calibration: a known transform, the jitter of a real still hand taken
// from a shipped session, and a synthetic visitor walking the calibration targets.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "curtain/input/homography.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/pcap/pcap_file.hpp"

namespace curtain::testing {

// KinectV2-OSC metres (x right, y up) to a 640 x 480 world, as a sensor set beside and
// below the projector sees it: scaled, a little rotated, and in perspective.
inline constexpr input::Homography kTrueTransform{320.0, 40.0, 320.0, -25.0, -320.0, 288.0, 0.05, 0.08, 1.0};

inline input::Homography inverse(const input::Homography& h) {
  const double a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7], i = h[8];
  const double det = a * (e * i - f * k) - b * (d * i - f * g) + c * (d * k - e * g);
  return {(e * i - f * k) / det, (c * k - b * i) / det, (b * f - c * e) / det,
          (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
          (d * k - e * g) / det, (b * g - a * k) / det, (a * e - b * d) / det};
}

struct RawSample {
  std::int64_t time_ns = 0;
  double x = 0.0, y = 0.0;
};

// Every raw hand position the decoder reads from a capture, by source.
class RawRecorder final : public input::SourceSink, public input::ControlSink, public input::ObservationListener {
 public:
  bool sample(const sim::PointerSample&) override { return true; }
  void source_event(const input::SourceEvent&) override {}
  void control(const input::ControlRequest&) override {}
  void observed(const input::ObservationReport& r) override {
    if (r.source.empty()) return;
    by_source[std::string(r.source)].push_back({r.observation.time_ns, r.observation.x, r.observation.y});
  }
  std::map<std::string, std::vector<RawSample>> by_source;
};

// The offsets from its mean of the stillest second of any hand in `pcap_path` (the one
// whose farthest sample is nearest the mean), in the bridge's raw units, in time order.
inline std::vector<input::PlanePoint> still_hand_jitter(const std::string& pcap_path) {
  RawRecorder recorder;
  input::InputDef def;
  for (auto& m : def.mappings) m.filter_min_cutoff_hz = 0.0f;  // raw, as calibrate reads it
  input::OscDecoder decoder(def, input::TrackerContext{}, recorder, recorder);
  decoder.set_listener(&recorder);
  pcap::PcapReader reader;
  std::string error;
  if (!reader.open(pcap_path, error)) return {};
  pcap::UdpDatagram d;
  while (reader.next(d)) {
    decoder.decode(d.payload.data(), d.payload.size(), input::Sender{d.src_addr, d.src_port, d.dst_port}, d.time_ns);
  }
  std::vector<input::PlanePoint> best;
  double best_reach = std::numeric_limits<double>::infinity();
  constexpr std::int64_t kSecond = 1'000'000'000;
  for (const auto& [source, samples] : recorder.by_source) {
    for (std::size_t first = 0, last = 0; first < samples.size(); ++first) {
      while (last < samples.size() && samples[last].time_ns - samples[first].time_ns < kSecond) ++last;
      if (last == samples.size()) break;
      double mx = 0.0, my = 0.0;
      for (std::size_t i = first; i < last; ++i) mx += samples[i].x, my += samples[i].y;
      mx /= static_cast<double>(last - first);
      my /= static_cast<double>(last - first);
      double reach = 0.0;
      for (std::size_t i = first; i < last; ++i)
        reach = std::max(reach, std::hypot(samples[i].x - mx, samples[i].y - my));
      if (reach < best_reach) {
        best_reach = reach;
        best.clear();
        for (std::size_t i = first; i < last; ++i) best.push_back({samples[i].x - mx, samples[i].y - my});
      }
    }
  }
  return best;
}

// A visitor walking `targets` at 30 Hz: for each, 0.5 s moving from the last one, then
// 1.5 s holding at its raw point under `truth`'s inverse, with `jitter` replayed (in a
// loop) on top. Starts 0.5 s in, at the first target's point.
inline std::vector<RawSample> calibration_stream(const std::vector<input::PlanePoint>& jitter,
                                                 const input::Homography& truth,
                                                 const std::vector<input::PlanePoint>& targets) {
  constexpr std::int64_t kFrame = 33'333'333;
  const input::Homography to_raw = inverse(truth);
  std::vector<RawSample> out;
  std::int64_t t = 500'000'000;
  std::size_t j = 0;
  input::PlanePoint from = *input::apply(to_raw, targets.front().x, targets.front().y);
  for (const auto& target : targets) {
    const input::PlanePoint at = *input::apply(to_raw, target.x, target.y);
    for (int f = 0; f < 15; ++f, t += kFrame) {
      const double s = (f + 1) / 15.0;
      out.push_back({t, from.x + (at.x - from.x) * s, from.y + (at.y - from.y) * s});
    }
    for (int f = 0; f < 45; ++f, t += kFrame) {
      const input::PlanePoint wobble = jitter.empty() ? input::PlanePoint{} : jitter[j++ % jitter.size()];
      out.push_back({t, at.x + wobble.x, at.y + wobble.y});
    }
    from = at;
  }
  return out;
}

}  // namespace curtain::testing
