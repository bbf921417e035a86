#include "curtain/app/source_inspector.hpp"

#include <algorithm>
#include <cstdio>

#include "curtain/app/startup.hpp"
#include "curtain/input/net_address.hpp"

namespace curtain::app {

std::string gate_text(const input::MappingDef& m, const input::GateReading& g) {
  if (m.gate == input::GateMode::none) return "";
  const char* what = m.gate == input::GateMode::depth ? "depth" : "in front of the torso";
  char text[160];
  if (!g.measured) {
    std::snprintf(text, sizeof text, "%s: no reading (%s), gate closed", what,
                  m.gate == input::GateMode::depth ? "the bridge sent no depth" : "no fresh torso");
  } else {
    std::snprintf(text, sizeof text, "%s %.2f m, gate %.2f .. %.2f m: %s", what, static_cast<double>(g.value_m),
                  static_cast<double>(m.gate_min_m), static_cast<double>(m.gate_max_m), g.open ? "open" : "closed");
  }
  return text;
}

void SourceInspector::configure(const config::Config& config) {
  std::lock_guard lock(mutex_);
  def_ = config.input;
  // The raw point is drawn where the ranges alone put it: with a transform, the gap to the
  // mapped point is what the calibration corrects. Cleared once here, not per sample.
  for (auto& m : def_.mappings) m.transform.clear();
  for (auto& c : def_.custom) c.mapping.transform.clear();
  context_ = tracker_context(config);
}

const input::MappingDef& SourceInspector::mapping_of(input::Dialect d, std::int16_t custom) const {
  if (d == input::Dialect::custom && custom >= 0 && static_cast<std::size_t>(custom) < def_.custom.size()) {
    return def_.custom[static_cast<std::size_t>(custom)].mapping;
  }
  const auto index = std::min(static_cast<std::size_t>(d), def_.mappings.size() - 1);
  return def_.mappings[index];
}

void SourceInspector::observed(const input::ObservationReport& r) {
  const input::Observation& o = r.observation;
  std::lock_guard lock(mutex_);
  const input::MappingDef& m = mapping_of(o.dialect, o.custom);
  // Rejected observations have no source yet: keyed by what would have been its identity.
  std::string key = r.source.empty() ? std::string(input::dialect_name(o.dialect)) + ":" +
                                           input::format_ipv4(o.sender.address) + ":" + std::to_string(o.sender.port) +
                                           ":" + std::string(o.user) + ":" + std::string(o.joint)
                                     : std::string(r.source);
  auto it = std::find_if(seen_.begin(), seen_.end(), [&](const Seen& s) { return s.key == key; });
  if (it == seen_.end()) {
    if (seen_.size() >= kMaxSources) {
      it = std::min_element(seen_.begin(), seen_.end(),
                            [](const Seen& a, const Seen& b) { return a.time_ns < b.time_ns; });
    } else {
      seen_.emplace_back();
      it = seen_.end() - 1;
    }
    it->key = std::move(key);
  }
  it->time_ns = o.time_ns;
  render::InputMarker& marker = it->marker;
  marker.label = std::string(input::dialect_name(o.dialect));
  if (!o.user.empty()) marker.label += " " + std::string(o.user);
  if (!o.joint.empty()) marker.label += " " + std::string(o.joint);
  const auto raw = input::map_to_world(m, context_, o.x, o.y);
  marker.raw = raw ? std::array<float, 2>{raw->x, raw->y} : std::array<float, 2>{NAN, NAN};
  marker.has_world = r.world.has_value();
  if (r.world) marker.world = {r.world->x, r.world->y};
  marker.gate = gate_text(m, r.gate);
  marker.reason = r.verdict == input::Verdict::accepted ? "" : input::verdict_name(r.verdict);
}

std::vector<render::InputMarker> SourceInspector::markers(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  std::vector<const Seen*> shown;
  for (const Seen& s : seen_) {
    if (now_ns - s.time_ns <= kShownNs) shown.push_back(&s);
  }
  std::sort(shown.begin(), shown.end(), [](const Seen* a, const Seen* b) { return a->time_ns > b->time_ns; });
  std::vector<render::InputMarker> out;
  for (const Seen* s : shown) out.push_back(s->marker);
  return out;
}

}  // namespace curtain::app
