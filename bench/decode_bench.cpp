// Decode throughput per dialect: messages per second through the one decode entry
// (validation, oscpack, dialect, source table, filters), one core. Target: >= 200,000/s.
#include <benchmark/benchmark.h>

#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

#include "curtain/input/osc_decoder.hpp"

namespace {

using namespace curtain::input;
using Bytes = std::vector<std::uint8_t>;

struct NullSink final : SourceSink, ControlSink {
  std::uint64_t samples = 0;
  bool sample(const curtain::sim::PointerSample&) override {
    ++samples;
    return true;
  }
  void source_event(const SourceEvent&) override {}
  void control(const ControlRequest&) override {}
};

template <class Write>
Bytes osc(Write&& write) {
  std::vector<char> buffer(4096);
  osc::OutboundPacketStream p(buffer.data(), buffer.size());
  write(p);
  return Bytes(reinterpret_cast<const std::uint8_t*>(p.Data()),
               reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size());
}

// A frame of each bridge as it is sent: datagrams and how many messages they hold.
struct Frame {
  std::vector<Bytes> datagrams;
  int messages;
};

Frame frame_of(int dialect, int n) {
  const float x = 0.3f + 0.001f * static_cast<float>(n % 100);
  switch (dialect) {
    case 0:  // Synapse: one bundle, two hands and the torso in screen px
      return {{osc([&](auto& p) {
                p << osc::BeginBundleImmediate;
                for (const char* j : {"/righthand_pos_screen", "/lefthand_pos_screen", "/torso_pos_screen"}) {
                  p << osc::BeginMessage(j) << 640.0f * x << 200.0f << 2000.0f << osc::EndMessage;
                }
                p << osc::EndBundle;
              })},
              3};
    case 1:  // OSCeleton: one bundle of /joint sifff
      return {{osc([&](auto& p) {
                p << osc::BeginBundleImmediate;
                for (const char* j : {"r_hand", "l_hand", "torso", "head"}) {
                  p << osc::BeginMessage("/joint") << j << osc::int32{1} << x << 0.4f << 2.0f << osc::EndMessage;
                }
                p << osc::EndBundle;
              })},
              4};
    case 2:  // TUIO: source, alive, two sets, fseq
      return {{osc([&](auto& p) {
                p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "source"
                  << "bench@127.0.0.1" << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "alive"
                  << osc::int32{1} << osc::int32{2} << osc::EndMessage;
                for (int id : {1, 2}) {
                  p << osc::BeginMessage("/tuio/2Dcur") << "set" << osc::int32{id} << x << 0.5f << 0.0f << 0.0f << 0.0f
                    << osc::EndMessage;
                }
                p << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{n} << osc::EndMessage << osc::EndBundle;
              })},
              5};
    default:  // KinectV2-OSC: bare messages, one datagram per joint
      return {{osc([&](auto& p) {
                 p << osc::BeginMessage("/bodies/72057594037928243/joints/HandRight") << x << 0.2f << 2.0f << "Tracked"
                   << osc::EndMessage;
               }),
               osc([&](auto& p) {
                 p << osc::BeginMessage("/bodies/72057594037928243/joints/HandLeft") << x << 0.1f << 2.0f << "Tracked"
                   << osc::EndMessage;
               }),
               osc([&](auto& p) {
                 p << osc::BeginMessage("/bodies/72057594037928243/joints/SpineMid") << 0.0f << 0.0f << 2.3f
                   << "Tracked" << osc::EndMessage;
               })},
              3};
  }
}

void BM_Decode(benchmark::State& state) {
  const int dialect = static_cast<int>(state.range(0));
  std::vector<Frame> frames;
  for (int n = 0; n < 64; ++n) frames.push_back(frame_of(dialect, n));
  NullSink sink;
  InputDef def;
  OscDecoder input(def, TrackerContext{}, sink, sink);
  const Sender from{0x7f000001, 40000, 12345};
  std::int64_t t = 0;
  std::int64_t messages = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const Frame& f = frames[k++ % frames.size()];
    for (const Bytes& d : f.datagrams) input.decode(d.data(), d.size(), from, t);
    t += 33'333'333;  // 30 Hz, like the bridges
    messages += f.messages;
  }
  state.counters["messages_per_s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
  state.SetLabel(dialect == 0 ? "synapse" : dialect == 1 ? "osceleton" : dialect == 2 ? "tuio" : "kinectv2");
}
BENCHMARK(BM_Decode)->DenseRange(0, 3);

// The hostile case (docs/security.md, What is defended): a flood of TUIO frames whose alive list
// names 1,023 cursors, each frame a new list (ids shifted by one), so every commit both
// ends and keeps hundreds of ids. Frames per second through the decode entry.
void BM_DecodeTuioAliveFlood(benchmark::State& state) {
  std::vector<char> buffer(16384);
  std::vector<Bytes> frames;
  for (int n = 0; n < 8; ++n) {
    osc::OutboundPacketStream p(buffer.data(), buffer.size());
    p << osc::BeginBundleImmediate << osc::BeginMessage("/tuio/2Dcur") << "alive";
    for (int id = 0; id < 1023; ++id) p << osc::int32{id + n * 100};
    p << osc::EndMessage << osc::BeginMessage("/tuio/2Dcur") << "fseq" << osc::int32{n + 1} << osc::EndMessage
      << osc::EndBundle;
    frames.emplace_back(reinterpret_cast<const std::uint8_t*>(p.Data()),
                        reinterpret_cast<const std::uint8_t*>(p.Data()) + p.Size());
  }
  NullSink sink;
  InputDef def;
  OscDecoder input(def, TrackerContext{}, sink, sink);
  std::int64_t t = 0, fseq_base = 0, count = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    // fseq grows without end, so no frame is ever dropped as late.
    Bytes f = frames[k % frames.size()];
    const std::int32_t fseq = static_cast<std::int32_t>(++fseq_base);
    for (int b = 0; b < 4; ++b)
      f[f.size() - 4 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(fseq >> (24 - 8 * b));
    input.decode(f.data(), f.size(), Sender{0x7f000001, 40000, 3333}, t);
    t += 1'000'000;
    ++k;
    ++count;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeTuioAliveFlood);

}  // namespace
