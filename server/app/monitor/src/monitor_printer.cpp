#include "curtain/app/monitor_printer.hpp"

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>

#include "curtain/input/net_address.hpp"
#include "curtain/util/json.hpp"

namespace curtain::app {

namespace {

constexpr int kFloatDigits = 9;  // a float's shortest round trip; the wire carries floats

// Text from the wire as JSON-safe ASCII: bytes outside printable ASCII become \xNN, so
// a hostile address can neither break the line nor its UTF-8.
std::string wire_text(std::string_view text, std::size_t limit = 256) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  if (text.size() > limit) out += "...";
  return out;
}

std::string sender_text(const input::Sender& s) { return input::format_ipv4(s.address) + ":" + std::to_string(s.port); }

// The address a malformed datagram starts with, if its first bytes are a string at all.
std::string_view leading_string(const std::uint8_t* bytes, std::size_t size) {
  std::size_t n = 0;
  while (n < size && n < 256 && bytes[n] != 0) ++n;
  return std::string_view(reinterpret_cast<const char*>(bytes), n);
}

}  // namespace

MonitorPrinter::MonitorPrinter(const config::Config& config, LineOut out) : config_(config), out_(std::move(out)) {}

MonitorPrinter::MonitorPrinter(const config::Config& config, std::FILE* out)
    : MonitorPrinter(config, [out](std::string_view line) {
        std::fwrite(line.data(), 1, line.size(), out);
        std::fputc('\n', out);
        std::fflush(out);  // a pipe into jq or a file being tailed sees every line at once
      }) {}

void MonitorPrinter::emit(const std::string& line) {
  out_(line);
  ++lines_;
}

void MonitorPrinter::dropped(std::int64_t time_ns, std::uint64_t kernel_dropped, std::uint64_t lines_dropped) {
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(time_ns) * 1e-9, 12);
  j.field("kind", "dropped");
  j.field("kernel_dropped", kernel_dropped);
  j.field("lines_dropped", lines_dropped);
  j.end_object();
  emit(j.str());
}

void MonitorPrinter::datagram(input::OscDecoder& decoder, const std::uint8_t* bytes, std::size_t size,
                              const input::Sender& from, std::int64_t time_ns) {
  time_ns_ = time_ns;
  const input::DatagramOutcome outcome = decoder.decode(bytes, size, from, time_ns);
  if (outcome == input::DatagramOutcome::decoded) return;
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(time_ns) * 1e-9, 12);
  j.field("kind", outcome == input::DatagramOutcome::malformed ? "malformed" : "oversized");
  j.field("sender", sender_text(from));
  j.field("bytes", static_cast<std::uint64_t>(size));
  j.field("address", wire_text(leading_string(bytes, size)));
  j.end_object();
  emit(j.str());
}

void MonitorPrinter::message_line(const char* kind, const input::UnrecognisedMessage& m) {
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(time_ns_) * 1e-9, 12);
  j.field("kind", kind);
  j.key("dialect");
  if (m.dialect) {
    j.value(input::dialect_name(*m.dialect));
  } else if (m.control) {
    j.value("control");
  } else {
    j.null();
  }
  j.field("address", wire_text(m.address));
  j.field("tags", wire_text(m.tags));
  j.field("sender", sender_text(m.sender));
  if (std::string_view(kind) == "unknown") {
    // The verdict the log gives: the form the address takes, and where it was counted.
    j.key("form");
    if (m.form.empty()) {
      j.null();
    } else {
      j.value(std::string(m.form));
    }
    j.field("counter", input::counter_name(m));
  }
  j.end_object();
  emit(j.str());
}

void MonitorPrinter::unrecognised(const input::UnrecognisedMessage& m) { message_line("unknown", m); }
void MonitorPrinter::not_allowed(const input::UnrecognisedMessage& m) { message_line("not_allowed", m); }

void MonitorPrinter::control(const input::ControlRequest& r) {
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(time_ns_) * 1e-9, 12);
  j.field("kind", "control");
  j.field("address", input::control_address(r.kind));
  j.field("sender", sender_text(r.sender));
  j.end_object();
  emit(j.str());
}

void MonitorPrinter::control_rejected(const input::ControlRequest& r) {
  input::UnrecognisedMessage m;
  m.address = input::control_address(r.kind);
  m.sender = r.sender;
  message_line("not_allowed", m);
}

const input::MappingDef& MonitorPrinter::mapping_of(const input::Observation& o) const {
  if (o.dialect == input::Dialect::custom && o.custom >= 0 &&
      static_cast<std::size_t>(o.custom) < config_.input.custom.size()) {
    return config_.input.custom[static_cast<std::size_t>(o.custom)].mapping;
  }
  const auto index = std::min(static_cast<std::size_t>(o.dialect), config_.input.mappings.size() - 1);
  return config_.input.mappings[index];
}

void MonitorPrinter::observed(const input::ObservationReport& r) {
  const input::Observation& o = r.observation;
  const input::MappingDef& mapping = mapping_of(o);
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(o.time_ns) * 1e-9, 12);
  j.field("kind", "sample");
  std::string dialect = input::dialect_name(o.dialect);
  if (o.dialect == input::Dialect::custom && o.custom >= 0 &&
      static_cast<std::size_t>(o.custom) < config_.input.custom.size()) {
    dialect += "." + config_.input.custom[static_cast<std::size_t>(o.custom)].name;
  }
  j.field("dialect", dialect);
  j.key("source");
  if (r.source.empty()) {
    j.null();  // rejected before it became a source
  } else {
    j.value(wire_text(r.source));
  }
  j.field("sender", sender_text(o.sender));
  j.field("user", wire_text(o.user));
  j.field("joint", wire_text(o.joint));
  // As the bridge sent them: x and y in the units the mapping's ranges are in, z (the
  // depth) before its conversion to metres.
  j.key("raw").begin_array().value(o.x, kFloatDigits).value(o.y, kFloatDigits);
  if (o.has_depth) {
    j.value(o.z_sent, kFloatDigits);
  } else {
    j.null();
  }
  j.end_array();
  const char* xy_unit = input::coordinate_unit(o.dialect);
  j.key("raw_units").begin_array().value(xy_unit).value(xy_unit);
  if (o.has_depth) {
    j.value(o.z_unit);
  } else {
    j.null();
  }
  j.end_array();
  j.key("world");
  if (r.world) {
    j.begin_array().value(r.world->x, kFloatDigits).value(r.world->y, kFloatDigits).end_array();
  } else {
    j.null();
  }
  const bool accepted = r.verdict == input::Verdict::accepted;
  j.field("accepted", accepted);
  j.key("reason");
  if (accepted) {
    j.null();
  } else {
    j.value(input::verdict_name(r.verdict));
  }
  // The gate, as the raw-input overlay shows it: its mode and limits, and its reading
  // (the depth, or the distance in front of the torso) when it has one.
  if (mapping.gate != input::GateMode::none) {
    j.field("gate", mapping.gate == input::GateMode::depth ? "depth" : "torso_distance");
    j.key("gate_min_m").value(mapping.gate_min_m, kFloatDigits);
    j.key("gate_max_m").value(mapping.gate_max_m, kFloatDigits);
    if (r.gate.measured) j.key("gate_m").value(r.gate.value_m, kFloatDigits);
  }
  j.end_object();
  emit(j.str());
}

void MonitorPrinter::evicted(std::string_view source) {
  util::JsonWriter j;
  j.begin_object();
  j.key("t").value(static_cast<double>(time_ns_) * 1e-9, 12);
  j.field("kind", "evicted");
  j.field("source", wire_text(source));
  j.end_object();
  emit(j.str());
}

}  // namespace curtain::app
