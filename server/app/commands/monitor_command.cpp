#include "monitor_command.hpp"

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "curtain/app/monitor_printer.hpp"
#include "curtain/app/packet_source.hpp"
#include "curtain/app/startup.hpp"
#include "curtain/util/line_writer.hpp"
#include "curtain/util/logger.hpp"
#include "curtain/util/signals.hpp"

namespace curtain::app {

namespace {

constexpr std::int64_t kDropLineEveryNs = 1'000'000'000;
// How long the lines still waiting at the end may take to go out; then they count as
// dropped (a reader that stopped reading must not keep monitor from ending).
constexpr auto kFinishWithin = std::chrono::milliseconds(500);

// A `dropped` line at most once a second, and only when a count grew since the last.
class DropReport {
 public:
  void maybe_print(MonitorPrinter& printer, std::int64_t now_ns, std::uint64_t kernel, std::uint64_t lines,
                   bool at_end = false) {
    if (kernel == kernel_ && lines == lines_) return;
    if (!at_end && now_ns < next_ns_) return;
    kernel_ = kernel;
    lines_ = lines;
    next_ns_ = now_ns + kDropLineEveryNs;
    printer.dropped(now_ns, kernel, lines);
  }

 private:
  std::uint64_t kernel_ = 0, lines_ = 0;
  std::int64_t next_ns_ = 0;
};

// The decoder, the printer and the writer behind a source. Live, every call comes on the
// network thread; from a recording, on this one: either way one thread, so no lock.
class MonitorSink final : public PacketSink {
 public:
  MonitorSink(const config::Config& cfg, util::LineWriter& out)
      : out_(out),
        printer_(cfg, [this](std::string_view line) { out_.line(line); }),
        decoder_(cfg.input, tracker_context(cfg), printer_, printer_) {
    decoder_.set_listener(&printer_);
  }
  // Read on the tick for the `dropped` line (the live sockets'; none for a recording). Set
  // once the network thread runs, hence atomic.
  void set_kernel_drops(const input::UdpListener* listener) { listener_.store(listener, std::memory_order_release); }
  // Keeps the sockets' last count, for a listener about to be destroyed.
  void keep_kernel_drops() {
    kernel_kept_ = kernel_dropped();
    listener_.store(nullptr, std::memory_order_release);
  }

  void packet(const Packet& p) override { printer_.datagram(decoder_, p.data, p.size, p.from, p.stamp_ns); }
  void tick(std::int64_t now_ns) override {
    decoder_.expire(now_ns);
    drops_.maybe_print(printer_, now_ns, kernel_dropped(), out_.dropped());
    out_.pump();
  }
  void finish(std::int64_t now_ns) {
    drops_.maybe_print(printer_, now_ns, kernel_dropped(), out_.dropped(), true);
    out_.finish(std::chrono::steady_clock::now() + kFinishWithin);
  }
  std::uint64_t kernel_dropped() const {
    const input::UdpListener* listener = listener_.load(std::memory_order_acquire);
    return listener ? listener->kernel_dropped() : kernel_kept_;
  }
  const input::OscCounters& counters() const { return decoder_.counters(); }
  std::uint64_t lines() const { return printer_.lines(); }

 private:
  util::LineWriter& out_;
  MonitorPrinter printer_;
  input::OscDecoder decoder_;
  DropReport drops_;
  std::atomic<const input::UdpListener*> listener_{nullptr};
  std::uint64_t kernel_kept_ = 0;
};

// A recording as fast as it reads, one tick's worth of its time at a time, until its end
// or a stop; returns the replay time reached.
std::int64_t monitor_recording(RecordedPackets& packets, util::SignalWatch& signals) {
  constexpr std::int64_t kSliceNs = 100'000'000;
  std::int64_t t = 0;
  while (!packets.exhausted() && !signals.stop_requested()) {
    t += kSliceNs;
    packets.deliver_until(t);
  }
  return t;
}

void wait_for_stop(const MonitorOptions& o, util::SignalWatch& signals) {
  // The watcher's deadline is what ends it; this is the same end, should the watcher be missing.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(std::min(o.duration_s, 3.0e9)));
  while (!signals.stop_requested() && (o.duration_s <= 0.0 || std::chrono::steady_clock::now() < end)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

int run_monitor(const MonitorOptions& o, util::Logger& log, util::SignalWatch& signals) {
  const std::optional<config::Config> loaded = load_config(o.config_path, o.sets, log);
  if (!loaded) return 2;
  const config::Config& cfg = *loaded;
  if (cfg.input.osc.ports.empty() && o.session.empty()) {
    log.error("osc.ports is []: there is nothing to monitor");
    return 2;
  }
  // stdout may be a pipe nobody reads: lines that do not fit are dropped and counted,
  // and the network thread never blocks on it.
  util::LineWriter out(STDOUT_FILENO);
  MonitorSink sink(cfg, out);
  signals.stop_after(o.duration_s);  // --duration: the same flag as SIGTERM
  std::string error;
  std::int64_t end_ns = 0;
  if (!o.session.empty()) {
    std::unique_ptr<RecordedPackets> packets = RecordedPackets::open(o.session, cfg, log, error);
    if (!packets) {
      log.error("monitor: " + error);
      return 2;
    }
    packets->start(sink, error);
    log.info("monitor reading " + o.session + ": one JSON line per sample on stdout");
    end_ns = monitor_recording(*packets, signals);
  } else {
    const std::int64_t origin = steady_ns();
    LivePackets packets(cfg.input.osc, origin, log);
    if (!packets.start(sink, error)) {
      log.error(error + ": nothing to monitor");
      return 1;
    }
    sink.set_kernel_drops(&packets.listener());
    log.info("monitor listening on " + packets.describe() + ": one JSON line per sample on stdout");
    wait_for_stop(o, signals);
    packets.stop();  // the network thread is gone: the sink is ours
    sink.keep_kernel_drops();
    end_ns = steady_ns() - origin;
  }
  sink.finish(end_ns);
  const input::OscCounters& c = sink.counters();
  log.info("monitor: " + std::to_string(c.datagrams) + " datagrams, " + std::to_string(sink.lines()) + " lines (" +
           std::to_string(c.malformed) + " malformed, " + std::to_string(c.unknown) + " unknown, " +
           std::to_string(c.rejected) + " not allowed); " + std::to_string(sink.kernel_dropped()) +
           " datagrams dropped by the kernel (the socket buffer was full), " + std::to_string(out.dropped()) +
           " lines not printed (stdout did not keep up)");
  return 0;
}

}  // namespace curtain::app
