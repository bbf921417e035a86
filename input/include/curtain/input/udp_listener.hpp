// The network side: one Asio UDP socket per configured port, all read on one network
// thread. Every datagram is stamped when it is read and handed to a callback (which
// records and decodes it), with the kernel's receive time beside the stamp. Sends (status replies, keep-alives, events)
// are posted to the same thread, since an Asio socket is not safe to use from two threads at once.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "curtain/input/input_def.hpp"
#include "curtain/input/net_address.hpp"
#include "curtain/input/source_tracker.hpp"
#include "curtain/util/logger.hpp"

namespace curtain::input {

class UdpListener {
 public:
  struct Callbacks {
    // A datagram arrived. Network thread. `steady_ns` is its stamp (std::chrono::steady_clock
    // ns, read after recvmmsg returned: the watermark of docs/architecture.md, Time, needs
    // a stamp taken while the busy flag is up). `received_steady_ns` is when the kernel
    // received it (SO_TIMESTAMPNS, moved onto the steady clock), <= steady_ns; steady_ns
    // when the kernel gave no timestamp. It only measures latency; nothing is decided by it.
    std::function<void(const std::uint8_t* data, std::size_t size, const Sender& from, std::int64_t steady_ns,
                       std::int64_t received_steady_ns)>
        datagram;
    // About every 100 ms, on the network thread.
    std::function<void(std::int64_t steady_ns)> tick;
    // One line for the log.
    std::function<void(util::LogLevel level, const std::string& line)> log;
  };

  UdpListener(const OscDef& def, Callbacks callbacks);
  ~UdpListener();
  UdpListener(const UdpListener&) = delete;
  UdpListener& operator=(const UdpListener&) = delete;

  // Binds every port it can (a port that cannot be bound is logged once and skipped;
  // the rest and the mouse keep working) and starts the network thread.
  void start();
  // Stops the thread; pending sends are dropped. Safe to call twice.
  void stop();

  // Sends `bytes` to `to` from the socket bound to `local_port`, or from an unbound
  // socket when 0 or not ours. Thread-safe; the send happens on the network thread.
  void send(const Endpoint& to, std::vector<std::uint8_t> bytes, std::uint16_t local_port = 0);

  // Runs `task` on the network thread, in order with the datagrams and ticks: how the
  // owner hands the network thread new settings without sharing them. Dropped after stop().
  void post(std::function<void()> task);

  std::vector<std::uint16_t> bound_ports() const;
  // True while a datagram is being stamped and handled: a substep must wait for it
  // (docs/architecture.md, Time) so no sample stamped before its boundary can miss it.
  bool busy() const { return busy_.load(std::memory_order_seq_cst); }
  std::uint64_t send_failures() const { return send_failures_.load(); }
  // Datagrams the kernel dropped on our sockets because their buffers were full.
  std::uint64_t kernel_dropped() const { return kernel_dropped_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> busy_{false};
  std::atomic<std::uint64_t> send_failures_{0};
  std::atomic<std::uint64_t> kernel_dropped_{0};
};

}  // namespace curtain::input
