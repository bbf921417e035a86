// The raw-input overlay's data: what the tracker last saw of each source (raw point,
// mapped point, gate reading, why its last sample did nothing), kept while the overlay is
// up. It listens on the decoding thread and hands the window a copy, so the renderer
// reads a snapshot and the tracker never waits on the window.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/input/source_tracker.hpp"
#include "curtain/render/input_overlay.hpp"

namespace curtain::app {

class SourceInspector final : public input::ObservationListener {
 public:
  explicit SourceInspector(const config::Config& config) { configure(config); }
  void configure(const config::Config& config);

  // Decoding thread (the hub's decode lock is held).
  void observed(const input::ObservationReport& report) override;

  // Any thread: the sources heard within the last kShownNs before `now_ns` (run time),
  // as overlay markers, newest first.
  std::vector<render::InputMarker> markers(std::int64_t now_ns) const;
  // A source silent this long leaves the overlay.
  static constexpr std::int64_t kShownNs = 2'000'000'000;
  // Sources kept at once; the longest silent makes room for a new one.
  static constexpr std::size_t kMaxSources = 64;

 private:
  struct Seen {
    std::string key;
    std::int64_t time_ns = 0;
    render::InputMarker marker;
  };
  const input::MappingDef& mapping_of(input::Dialect d, std::int16_t custom) const;

  mutable std::mutex mutex_;
  input::InputDef def_;  // the config's, every transform cleared (see configure)
  input::TrackerContext context_;
  std::vector<Seen> seen_;
};

// The gate's reading as the overlay shows it, e.g. "depth 1.82 m, gate 0.25 .. 10 m: open".
std::string gate_text(const input::MappingDef& mapping, const input::GateReading& reading);

}  // namespace curtain::app
