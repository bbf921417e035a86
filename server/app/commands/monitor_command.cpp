#include "monitor_command.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <thread>

#include "curtain/app/monitor_printer.hpp"
#include "curtain/app/startup.hpp"
#include "curtain/input/udp_listener.hpp"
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

}  // namespace

int run_monitor(const MonitorOptions& o, util::Logger& log, util::SignalWatch& signals) {
  const std::optional<config::Config> loaded = load_config(o.config_path, o.sets, log);
  if (!loaded) return 2;
  const config::Config& cfg = *loaded;
  if (cfg.input.osc.ports.empty()) {
    log.error("osc.ports is []: there is nothing to monitor");
    return 2;
  }
  // stdout may be a pipe nobody reads: lines that do not fit are dropped and counted,
  // and the network thread never blocks on it.
  util::LineWriter out(STDOUT_FILENO);
  MonitorPrinter printer(cfg, [&out](std::string_view line) { out.line(line); });
  input::OscDecoder decoder(cfg.input, tracker_context(cfg), printer, printer);
  decoder.set_listener(&printer);
  DropReport drops;
  const input::UdpListener* heard = nullptr;  // for the kernel's drop count, read on the tick
  const std::int64_t origin = steady_ns();
  // Everything below runs on the listener's one network thread, so the decoder, the
  // printer and the writer need no lock.
  input::UdpListener listener(
      cfg.input.osc, input::UdpListener::Callbacks{
                         [&](const std::uint8_t* d, std::size_t n, const input::Sender& from, std::int64_t steady,
                             auto&&...) { printer.datagram(decoder, d, n, from, steady - origin); },
                         [&](std::int64_t steady) {
                           decoder.expire(steady - origin);
                           drops.maybe_print(printer, steady - origin, heard->kernel_dropped(), out.dropped());
                           out.pump();
                         },
                         listener_log(log)});
  heard = &listener;
  signals.stop_after(o.duration_s);  // --duration: the same flag as SIGTERM
  listener.start();
  if (listener.bound_ports().empty()) {
    log.error("no OSC port could be bound: nothing to monitor");
    return 1;
  }
  std::string ports;
  for (const auto p : listener.bound_ports()) ports += (ports.empty() ? "" : ", ") + std::to_string(p);
  log.info("monitor listening on " + cfg.input.osc.bind + " port(s) " + ports + ": one JSON line per sample on stdout");
  // The watcher's deadline is what ends it; this is the same end, should the watcher be missing.
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                          std::chrono::duration<double>(std::min(o.duration_s, 3.0e9)));
  while (!signals.stop_requested() && (o.duration_s <= 0.0 || std::chrono::steady_clock::now() < end)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  listener.stop();  // the network thread is gone: the printer and the writer are ours
  drops.maybe_print(printer, steady_ns() - origin, listener.kernel_dropped(), out.dropped(), true);
  out.finish(std::chrono::steady_clock::now() + kFinishWithin);
  const input::OscCounters& c = decoder.counters();
  log.info("monitor: " + std::to_string(c.datagrams) + " datagrams, " + std::to_string(printer.lines()) + " lines (" +
           std::to_string(c.malformed) + " malformed, " + std::to_string(c.unknown) + " unknown, " +
           std::to_string(c.rejected) + " not allowed); " + std::to_string(listener.kernel_dropped()) +
           " datagrams dropped by the kernel (the socket buffer was full), " + std::to_string(out.dropped()) +
           " lines not printed (stdout did not keep up)");
  return 0;
}

}  // namespace curtain::app
