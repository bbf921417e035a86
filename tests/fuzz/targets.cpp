// The checks behind the four fuzz targets, shared by the libFuzzer entry points
// (fuzz_main.cpp) and the corpus test, which replays every saved input through them in the
// ordinary build. Each returns "" or what went wrong; the fuzzers abort on a problem.
#include "tests/fuzz/targets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <sstream>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "curtain/app/monitor_printer.hpp"
#include "curtain/config/load.hpp"
#include "curtain/config/save.hpp"
#include "curtain/input/osc_decoder.hpp"
#include "curtain/input/osc_scan.hpp"
#include "curtain/pcap/pcap_file.hpp"
#include "curtain/pcap/recorded_timeline.hpp"
#include "curtain/render/image_file.hpp"
#include "tests/fuzz/osc_agreement.hpp"
#include "tests/fuzz/strict_json.hpp"

namespace curtain::fuzz {

namespace {

// Accepts everything, and remembers the first non-finite sample, and the first verdict
// that contradicts itself (what curtain monitor and the raw-input overlay print).
struct CheckingSink final : input::SourceSink, input::ControlSink, input::ObservationListener {
  std::string problem;
  void observed(const input::ObservationReport& r) override {
    if (!problem.empty()) return;
    const bool gated = r.verdict == input::Verdict::gate || r.verdict == input::Verdict::no_torso ||
                       r.verdict == input::Verdict::no_depth;
    const bool reached_the_sim = r.verdict == input::Verdict::accepted || gated;
    if (reached_the_sim && (r.source.empty() || !r.world || !std::isfinite(r.world->x) || !std::isfinite(r.world->y))) {
      problem = "an accepted observation without a source or a finite world position";
    }
    if (r.gate.measured && !std::isfinite(r.gate.value_m)) problem = "a non-finite gate reading";
    if (gated && r.gate.open) problem = "a gate verdict with the gate open";
    if (r.verdict == input::Verdict::gate && !r.gate.measured) problem = "a gate verdict without a reading";
    if ((r.verdict == input::Verdict::no_torso || r.verdict == input::Verdict::no_depth) && r.gate.measured) {
      problem = "no torso or no depth, yet a reading";
    }
  }
  bool sample(const sim::PointerSample& s) override {
    if (problem.empty() && (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.strength))) {
      problem = "a non-finite sample reached the sim";
    }
    return true;
  }
  void source_event(const input::SourceEvent& e) override {
    // "custom.<32>:<address>:<port>:<user>:<joint>", with the user and joint cut where
    // they enter (a TUIO source name and its "#<session id>" a little longer).
    if (problem.empty() && e.id.size() > 5 * input::kMaxNameBytes) {
      problem = "a source key of " + std::to_string(e.id.size()) + " bytes: an id or joint from outside was not cut";
    }
  }
  void control(const input::ControlRequest&) override {}
};

input::InputDef decode_def() {
  input::InputDef def;
  def.max_sources = 16;  // small, so eviction runs too
  def.mappings[static_cast<std::size_t>(input::Dialect::synapse)].gate = input::GateMode::torso_distance;
  def.mappings[static_cast<std::size_t>(input::Dialect::kinectv2)].gate = input::GateMode::depth;
  def.allow = {"127.0.0.1", "10.0.0.2"};
  def.mappings[static_cast<std::size_t>(input::Dialect::azure)].gate = input::GateMode::torso_distance;
  def.mappings[static_cast<std::size_t>(input::Dialect::osceleton)].z_multiplier = 2.0f;
  // A calibrated perspective map, with its horizon line inside the TUIO square.
  def.mappings[static_cast<std::size_t>(input::Dialect::tuio)].transform = {640, 30, 0, -20, 480, 0, 0.8, -1.2, 1};
  // A custom mapping, so the pattern matching and argument picking are fuzzed too.
  input::CustomMappingDef custom;
  custom.name = "fuzz";
  custom.address = "/hands/{id}/{joint}";
  custom.z_arg = 2;
  custom.points = 2;
  custom.stride = 3;
  custom.end_address = "/hands/{id}/gone";
  custom.end_id_arg = 0;
  custom.ignore_addresses = {"/hands/*"};
  custom.mapping.gate = input::GateMode::depth;
  def.custom.push_back(custom);
  return def;
}

// Calls `decode_one(sender, time_ns)` three times, 16 ms and 2 s apart, from two senders
// (the second outside decode_def's input.allow), so the stateful parts (filters, TUIO
// frames, timeouts) see a stream.
template <class DecodeOne>
void as_a_stream(DecodeOne decode_one) {
  const input::Sender senders[] = {{0x7f000001, 50000, 12345}, {0x0a000003, 40000, 3333}};
  const std::int64_t times[] = {0, 16'000'000, 2'016'000'000};
  for (int k = 0; k < 3; ++k) decode_one(senders[k % 2], times[k]);
}
constexpr std::int64_t kEveryoneSilentNs = 10'000'000'000;  // long after every source's timeout

std::string config_problem(const std::vector<config::Diagnostic>& errors) {
  for (const auto& e : errors) {
    if (e.message.empty()) return "an error without a message";
    for (unsigned char ch : e.str()) {
      if (ch < 0x20 || ch >= 0x7f) return "a byte outside printable ASCII in: " + e.str();
    }
  }
  return "";
}

// A FILE* writing into memory (open_memstream), so the monitor target reads back exactly
// the bytes MonitorPrinter would have put on stdout.
class MemoryFile {
 public:
  MemoryFile() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryFile() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;
  std::FILE* file() const { return file_; }
  std::string text() {
    std::fflush(file_);
    return buffer_ ? std::string(buffer_, size_) : std::string();
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
};

using JsonType = StrictJson::Type;

// The fields of each line kind, as docs/calibration.md ("curtain monitor") lists them;
// `gate_m` is the one optional field (a sample whose gate measured).
const std::vector<std::string_view>* documented_fields(std::string_view kind) {
  static const std::vector<std::string_view> kSample = {"t",     "kind", "dialect",   "source", "sender",   "user",
                                                        "joint", "raw",  "raw_units", "world",  "accepted", "reason"};
  static const std::vector<std::string_view> kMessage = {"t", "kind", "dialect", "address", "tags", "sender"};
  static const std::vector<std::string_view> kUnknown = {"t",    "kind",   "dialect", "address",
                                                         "tags", "sender", "form",    "counter"};
  static const std::vector<std::string_view> kDatagram = {"t", "kind", "sender", "bytes", "address"};
  static const std::vector<std::string_view> kEvicted = {"t", "kind", "source"};
  static const std::vector<std::string_view> kControl = {"t", "kind", "address", "sender"};
  static const std::vector<std::string_view> kDropped = {"t", "kind", "kernel_dropped", "lines_dropped"};
  if (kind == "sample") return &kSample;
  if (kind == "unknown") return &kUnknown;
  if (kind == "not_allowed") return &kMessage;
  if (kind == "malformed" || kind == "oversized") return &kDatagram;
  if (kind == "evicted") return &kEvicted;
  if (kind == "control") return &kControl;
  if (kind == "dropped") return &kDropped;
  return nullptr;
}

bool is(const StrictJson* v, JsonType type) { return v && v->type == type; }
bool is_string_or_null(const StrictJson* v) { return is(v, JsonType::string) || is(v, JsonType::null); }

// Text from the wire reaches the line as printable ASCII (other bytes as \xNN), and so
// does every name curtain adds: a decoded string holding anything else came from a hole.
std::string unprintable_string(const StrictJson& v) {
  auto printable = [](std::string_view text) {
    for (const unsigned char ch : text) {
      if (ch < 0x20 || ch >= 0x7f) return false;
    }
    return true;
  };
  if (v.type == JsonType::string && !printable(v.text)) return "a string holding a non-printable character";
  for (const auto& key : v.keys) {
    if (!printable(key)) return "a key holding a non-printable character";
  }
  for (const auto& item : v.items) {
    if (std::string problem = unprintable_string(item); !problem.empty()) return problem;
  }
  return "";
}

// What is wrong with one printed line (without its '\n'), or "".
std::string monitor_line_problem(std::string_view line) {
  for (const unsigned char ch : line) {
    if (ch < 0x20 || ch == 0x7f) return "a raw control byte in the line";
    if (ch >= 0x80) return "a byte outside ASCII in the line";
  }
  std::string error;
  const std::optional<StrictJson> parsed = parse_strict_json(line, error);
  if (!parsed) return "not JSON (" + error + ")";
  const StrictJson& j = *parsed;
  if (j.type != JsonType::object) return "not a JSON object";
  const StrictJson* kind = j.member("kind");
  if (!is(kind, JsonType::string)) return "no \"kind\" string";
  const std::vector<std::string_view>* fields = documented_fields(kind->text);
  if (!fields) return "the undocumented kind \"" + kind->text + "\"";
  for (const std::string_view field : *fields) {
    if (!j.member(field)) return "a " + kind->text + " line without \"" + std::string(field) + "\"";
  }
  // A sample's gate: its mode and limits when the mapping has one, and its reading when measured.
  const bool sample = kind->text == "sample";
  const std::size_t optional_fields = (sample && j.member("gate") ? 3 : 0) + (sample && j.member("gate_m") ? 1 : 0);
  if (j.keys.size() != fields->size() + optional_fields) return "a " + kind->text + " line with an undocumented field";
  const StrictJson* t = j.member("t");
  if (!is(t, JsonType::number) || t->number < 0) return "a \"t\" that is not a time";
  for (const char* text_field : {"sender", "address", "tags", "user", "joint"}) {
    const StrictJson* v = j.member(text_field);
    if (v && v->type != JsonType::string) return "a \"" + std::string(text_field) + "\" that is not a string";
  }
  if (kind->text == "sample") {
    if (!is(j.member("dialect"), JsonType::string)) return "a sample without a dialect name";
    if (!is_string_or_null(j.member("source"))) return "a sample whose source is neither a string nor null";
    // raw: x and y are null only where the wire sent a non-finite float (JSON has none).
    const StrictJson* raw = j.member("raw");
    if (!is(raw, JsonType::array) || raw->items.size() != 3) return "a raw that is not [x, y, z]";
    for (const auto& r : raw->items) {
      if (r.type != JsonType::number && r.type != JsonType::null) return "a raw coordinate that is not a number";
    }
    const StrictJson* world = j.member("world");
    if (!is(world, JsonType::null) &&
        !(is(world, JsonType::array) && world->items.size() == 2 && world->items[0].type == JsonType::number &&
          world->items[1].type == JsonType::number)) {
      return "a world that is neither [x, y] nor null";
    }
    const StrictJson* accepted = j.member("accepted");
    const StrictJson* reason = j.member("reason");
    if (!is(accepted, JsonType::boolean) || !is_string_or_null(reason)) return "a sample without a verdict";
    if (accepted->boolean != (reason->type == JsonType::null)) return "a sample whose accepted and reason disagree";
    const StrictJson* units = j.member("raw_units");
    if (!is(units, JsonType::array) || units->items.size() != 3 || units->items[0].type != JsonType::string ||
        units->items[1].type != JsonType::string) {
      return "raw_units that are not [x unit, y unit, z unit or null]";
    }
    // (A z the wire sent as NaN is null with its unit; no depth is null with no unit.)
    if (units->items[2].type == JsonType::null && raw->items[2].type != JsonType::null) return "a z without a unit";
    const StrictJson* gate = j.member("gate_m");
    if (gate && gate->type != JsonType::number) return "a gate_m that is not a number";
    const StrictJson* mode = j.member("gate");
    if (gate && !mode) return "a gate_m without its gate";
    if (mode && (!is(mode, JsonType::string) || !is(j.member("gate_min_m"), JsonType::number) ||
                 !is(j.member("gate_max_m"), JsonType::number))) {
      return "a gate without its mode and limits";
    }
  } else if (kind->text == "unknown" || kind->text == "not_allowed") {
    if (!is_string_or_null(j.member("dialect"))) return "a dialect that is neither a name nor null";
  } else if (kind->text == "malformed" || kind->text == "oversized") {
    const StrictJson* bytes = j.member("bytes");
    if (!is(bytes, JsonType::number) || bytes->number < 0 || bytes->number != std::floor(bytes->number)) {
      return "a byte count that is not a count";
    }
  } else if (kind->text == "evicted") {
    if (!is(j.member("source"), JsonType::string)) return "an eviction without a source";
  } else if (kind->text == "dropped") {
    for (const char* count : {"kernel_dropped", "lines_dropped"}) {
      const StrictJson* v = j.member(count);
      if (!is(v, JsonType::number) || v->number < 0 || v->number != std::floor(v->number)) {
        return "a \"" + std::string(count) + "\" that is not a count";
      }
    }
  }
  return unprintable_string(j);
}

// What is wrong with everything monitor printed for one input, or "".
std::string monitor_output_problem(std::string_view printed, std::uint64_t lines) {
  if (!printed.empty() && printed.back() != '\n') return "the last line has no '\\n'";
  std::uint64_t seen = 0;
  for (std::size_t start = 0; start < printed.size(); ++seen) {
    const std::size_t end = printed.find('\n', start);
    const std::string_view line = printed.substr(start, end - start);
    if (std::string problem = monitor_line_problem(line); !problem.empty()) {
      return "line " + std::to_string(seen + 1) + ": " + problem + ": " + std::string(line.substr(0, 400));
    }
    start = end + 1;
  }
  // A newline from the wire would split one line in two (each half then fails above, but
  // a count that disagrees says so even if both halves parse).
  if (seen != lines) return std::to_string(lines) + " lines emitted, " + std::to_string(seen) + " printed";
  return "";
}

}  // namespace

// Each input is one UDP payload, decoded three times (16 ms and 2 s apart, from two
// senders) so the stateful parts (filters, TUIO frames, timeouts) see a stream.
std::string check_decode(const std::uint8_t* data, std::size_t size) {
  std::vector<input::ScannedMessage> layout;
  if (input::scan_layout(data, size, layout) == input::ScanResult::ok) {
    if (std::string problem = oscpack_disagreement(data, size, layout); !problem.empty()) {
      return "scan and oscpack disagree: " + problem;
    }
  }
  CheckingSink sink;
  input::OscDecoder decoder(decode_def(), input::TrackerContext{}, sink, sink);
  decoder.set_listener(&sink);
  as_a_stream([&](const input::Sender& from, std::int64_t time_ns) { decoder.decode(data, size, from, time_ns); });
  decoder.expire(kEveryoneSilentNs);
  if (!sink.problem.empty()) return sink.problem;
  if (decoder.counters().datagrams != 3) return "a datagram was not counted";
  return "";
}

// Each input is a whole capture file. Every datagram goes through the origin-marker
// parser, the recorded timeline and the decode entry, as in `curtain replay`.
std::string check_capture(const std::uint8_t* data, std::size_t size) {
  pcap::PcapReader reader;
  std::string error;
  if (!reader.open_memory(data, size, "fuzz.pcap", error)) return error.empty() ? "open failed without saying why" : "";
  CheckingSink sink;
  input::OscDecoder decoder(input::InputDef{}, input::TrackerContext{}, sink, sink);
  constexpr std::int64_t kMaxGapNs = 600'000'000'000;
  std::optional<pcap::RecordedTimeline> timeline;
  std::int64_t previous = 0;
  std::uint64_t datagrams = 0;
  pcap::UdpDatagram d;
  while (reader.next(d)) {
    ++datagrams;
    if (d.payload.size() > 65535) return "a payload larger than any UDP datagram";
    if (!timeline) {
      const auto origin = pcap::parse_origin_marker(d);
      timeline.emplace(origin.value_or(d.time_ns), kMaxGapNs);
      if (origin) continue;
    }
    const std::int64_t t = timeline->place(d.time_ns);
    if (t - previous > kMaxGapNs || previous - t > pcap::RecordedTimeline::kMaxBackwardNs) {
      return "a replay time step beyond the timeline's bounds";
    }
    previous = t;
    decoder.decode(d.payload.data(), d.payload.size(), input::Sender{d.src_addr, d.src_port, d.dst_port}, t);
  }
  if (!sink.problem.empty()) return sink.problem;
  if (reader.stats().udp != datagrams) return "datagrams returned and counted differ";
  if (reader.stats().truncated && reader.warning().empty()) return "truncated without a warning";
  return "";
}

// What toml++ prints for `node`, to compare two values.
std::string printed(const toml::node& node) {
  std::ostringstream s;
  node.visit([&](const auto& v) { s << v; });
  return s.str();
}

// calibrate's edits on the same text: the transform with its note, and the keys it
// replaces turned into comments. Accepted, the text reads back with the transform, and
// without every key it says it commented out.
std::string check_calibration_edits(std::string_view text) {
  config::TextEdits e;
  e.set = {{"mapping.kinectv2.transform", "[2.0, 0.0, 10.0, 0.0, 2.0, 20.0, 0.0, 0.0, 1.0]"}};
  e.note = "curtain calibrate --dialect kinectv2, 2026-01-01 00:00 UTC: 4 points";
  e.note_marker = "curtain calibrate";
  e.comment_out = {"mapping.kinectv2.x_min", "mapping.kinectv2.y_max", "mapping.kinectv2.mirror", "cloth.rows"};
  e.comment_out_note = "replaced by transform";
  const config::TextUpdate u = config::edit_toml_text(text, e);
  if (!u.ok) return u.error.empty() ? "the saver refused calibrate's edits without a reason" : "";
  try {
    const toml::table written = toml::parse(u.text);
    if (!written.at_path("mapping.kinectv2.transform").node()) return "calibrate's edits lost the transform";
    for (const std::string& key : u.commented_out) {
      if (written.at_path(key).node()) return "a key commented out is still a key: " + key;
    }
    for (const std::string& key : u.left) {
      if (!written.at_path(key).node()) return "a key left as it was is gone: " + key;
    }
  } catch (const toml::parse_error& error) {
    return "calibrate's edits wrote text that is not TOML: " + std::string(error.description());
  }
  return "";
}

// The saver on the same text, as `s` and calibrate would write into it: it writes TOML
// that reads back with every new value (update_toml_text checks the old ones itself), or
// it refuses with a printable reason. Text that is not TOML is always refused.
std::string check_saver(std::string_view text) {
  static const config::KeyChanges changes = {
      {"mapping.kinectv2.transform", "[2.0, 0.0, 10.0, 0.0, 2.0, 20.0, 0.0, 0.0, 1.0]"},
      {"cloth.spacing", "6.5"},
      {"custom.fuzz.address", "\"/a/#/\\\"b\\\"\""},
      {"mapping.kinectv2.x_max", "0.75"},
      {"render.output.0.corners", "[1.0, 2.0, 30.0, 0.0, 30.0, 20.0, 0.0, 20.0]"}};
  const config::TextUpdate u = config::update_toml_text(text, changes);
  if (!u.ok) {
    if (u.error.empty()) return "the saver refused without a reason";
    for (unsigned char ch : u.error) {
      if (ch < 0x20 || ch == 0x7f) return "a raw control character in the saver's reason: " + u.error;
    }
    return "";
  }
  if (!config::toml_limits_problem(text).empty()) return "the saver wrote into text over the limits";
  try {
    (void)toml::parse(text);
  } catch (const toml::parse_error&) {
    return "the saver wrote into text that is not TOML";
  }
  try {
    const toml::table written = toml::parse(u.text);
    for (const auto& [key, value] : changes) {
      const toml::table expected = toml::parse("v = " + value);
      // render.output.0.corners is the key corners of the first [[render.output]] table.
      std::string path = key;
      if (path.rfind("render.output.", 0) == 0) path.replace(13, 3, "[0].");
      const toml::node* got = written.at_path(path).node();
      if (!got || printed(*got) != printed(*expected.get("v"))) return "the saved text does not hold " + key;
    }
  } catch (const toml::parse_error& e) {
    return "the saver wrote text that is not TOML: " + std::string(e.description());
  }
  return check_calibration_edits(text);
}

// The first byte picks the path: even, the rest is a TOML file (also given to the saver);
// odd, the rest is --set lines, one per '\n'. Every error must have a message free of raw
// control characters.
std::string check_config(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return "";
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  config::Config c;
  std::vector<config::Diagnostic> errors;
  if (data[0] % 2 == 0) {
    config::apply_toml(rest, "fuzz.toml", c, errors);
  } else {
    for (std::size_t start = 0; start <= rest.size();) {
      const std::size_t end = std::min(rest.find('\n', start), rest.size());
      config::apply_assignment(rest.substr(start, end - start), c, errors);
      start = end + 1;
    }
  }
  if (errors.empty()) config::validate(c, errors);
  if (std::string problem = config_problem(errors); !problem.empty()) return problem;
  return data[0] % 2 == 0 ? check_saver(rest) : "";
}

// The input of check_decode, decoded the same way, with curtain monitor's printer as the
// decoder's sinks and listener, writing into memory. Every line it prints must be one
// line of strict JSON with a documented kind and that kind's fields, printable ASCII
// only, every number finite: hostile bytes on the LAN must not break a consumer of it.
std::string check_monitor(const std::uint8_t* data, std::size_t size) {
  config::Config config;
  config.input = decode_def();
  MemoryFile out;
  if (!out.file()) return "open_memstream failed";
  app::MonitorPrinter printer(config, out.file());
  input::OscDecoder decoder(config.input, input::TrackerContext{}, printer, printer);
  decoder.set_listener(&printer);
  as_a_stream(
      [&](const input::Sender& from, std::int64_t time_ns) { printer.datagram(decoder, data, size, from, time_ns); });
  decoder.expire(kEveryoneSilentNs);
  // The command's own line, as it closes after a flood: counts from this input.
  printer.dropped(kEveryoneSilentNs, decoder.counters().datagrams, decoder.counters().messages);
  return monitor_output_problem(out.text(), printer.lines());
}

// Each input is a whole image file, checked and decoded as render.texture is, under a
// small budget (1 M pixels, so a decode stays quick and within the fuzzer's memory). The
// header's verdict is the full check's when it refuses; an image that decodes has the
// header's size, within the budget, and all its pixels.
std::string check_image(const std::uint8_t* data, std::size_t size) {
  const render::ImageLimits limits{4096, 1 << 20};
  const std::span<const std::uint8_t> bytes(data, size);
  const render::ReadAt read = [&](std::uint64_t at, std::uint8_t* out, std::size_t n) {
    if (at > size || size - at < n) return false;
    std::memcpy(out, data + at, n);
    return true;
  };
  render::ImageHeader header;
  std::string header_problem = render::read_image_header(read, size, header);
  if (header_problem.empty()) header_problem = render::image_limits_problem(header, size, limits);
  render::RgbImage image;
  const std::string problem = render::decode_image_bytes(bytes, limits, image);
  if (!header_problem.empty()) {
    return problem == header_problem
               ? ""
               : "the header refused it (" + header_problem + ") but the full check said: " + problem;
  }
  if (!problem.empty())
    return problem.find_first_of("\n\r") == std::string::npos ? "" : "a reason of more than one line";
  if (image.width != header.width || image.height != header.height) return "decoded to another size than its header's";
  if (static_cast<std::int64_t>(image.width) * image.height > limits.max_pixels)
    return "decoded beyond the pixel budget";
  if (image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    return "decoded without all its pixels";
  }
  return "";
}

}  // namespace curtain::fuzz
