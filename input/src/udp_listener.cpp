#include "curtain/input/udp_listener.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <ctime>
#include <mutex>
#include <thread>

#include <netinet/in.h>
#include <sys/socket.h>
#include <asio.hpp>

namespace curtain::input {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
// CLOCK_REALTIME, the clock of the kernel's SO_TIMESTAMPNS receive timestamps.
std::int64_t realtime_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

constexpr std::size_t kReceiveBufferBytes = 65536;  // the largest UDP payload fits
constexpr std::size_t kBatch = 32;                  // datagrams per recvmmsg
constexpr auto kTick = std::chrono::milliseconds(100);
// Batches read per readiness before the thread turns to its other work (the tick, posted
// settings and sends, the stop): a flood that never empties the socket must not starve
// status replies and keep-alives, nor hold off the shutdown.
constexpr int kBatchesPerTurn = 8;

}  // namespace

struct UdpListener::Impl {
  struct Port {
    std::uint16_t number;
    asio::ip::udp::socket socket;
    std::uint32_t kernel_dropped = 0;  // the socket's drop count, as SO_RXQ_OVFL last said
    explicit Port(asio::io_context& io, std::uint16_t n) : number(n), socket(io) {}
  };
  // Room for one SO_RXQ_OVFL and one SO_TIMESTAMPNS control message per datagram.
  static constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(std::uint32_t)) + CMSG_SPACE(sizeof(timespec));
  // One batch of receive buffers, shared by every port (one network thread reads them).
  struct Batch {
    std::array<std::array<std::uint8_t, kReceiveBufferBytes>, kBatch> data;
    std::array<iovec, kBatch> iov;
    std::array<mmsghdr, kBatch> headers;
    std::array<sockaddr_in, kBatch> from;
    std::array<std::array<std::uint8_t, kControlBytes>, kBatch> control;
  };

  Impl(const OscDef& d, Callbacks c, std::atomic<bool>& b, std::atomic<std::uint64_t>& f, std::atomic<std::uint64_t>& k)
      : def(d),
        callbacks(std::move(c)),
        busy(b),
        send_failures(f),
        kernel_dropped(k),
        work(asio::make_work_guard(io)),
        timer(io),
        sender(io) {}

  void log(util::LogLevel level, const std::string& line) {
    if (callbacks.log) callbacks.log(level, line);
  }

  void bind_all() {
    asio::error_code ec;
    const auto address = asio::ip::make_address_v4(def.bind, ec);
    if (ec) {
      log(util::LogLevel::error, "osc.bind \"" + def.bind + "\" is not an IPv4 address: OSC input is off");
      return;
    }
    for (int number : def.ports) {
      auto port = std::make_unique<Port>(io, static_cast<std::uint16_t>(number));
      const asio::ip::udp::endpoint at(address, port->number);
      port->socket.open(asio::ip::udp::v4(), ec);
      if (!ec) port->socket.bind(at, ec);
      if (ec) {
        log(util::LogLevel::warn, "cannot listen on " + def.bind + ":" + std::to_string(number) + " (" + ec.message() +
                                      "); carrying on without it");
        continue;
      }
      set_receive_buffer(*port);
      // Ask the kernel to attach the socket's drop count to every datagram, so a full
      // buffer shows in osc.kernel_dropped instead of passing unseen.
      const int on = 1;
      if (setsockopt(port->socket.native_handle(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) != 0) {
        log(util::LogLevel::warn, "SO_RXQ_OVFL not available: datagrams the kernel drops will not be counted");
      }
      // And its receive time, for the latency from arrival to substep and frame.
      if (setsockopt(port->socket.native_handle(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
        log(util::LogLevel::warn,
            "SO_TIMESTAMPNS not available: latency is measured from when curtain reads a datagram");
      }
      ports.push_back(std::move(port));
    }
    // Replies, keep-alives and events leave from the listeners' address (loopback unless
    // osc.bind says otherwise), never from every interface.
    sender.open(asio::ip::udp::v4(), ec);
    if (!ec) sender.bind(asio::ip::udp::endpoint(address, 0), ec);
    if (ec) log(util::LogLevel::warn, "cannot bind the sending socket to " + def.bind + " (" + ec.message() + ")");
  }

  // Asks for osc.receive_buffer bytes. The kernel caps SO_RCVBUF at net.core.rmem_max;
  // root may exceed it with SO_RCVBUFFORCE. Logs what it got.
  void set_receive_buffer(Port& port) {
    const int wanted = def.receive_buffer;
    const int fd = port.socket.native_handle();
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &wanted, sizeof wanted) != 0) {
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &wanted, sizeof wanted);
    }
    int got = 0;
    socklen_t len = sizeof got;
    getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got, &len);
    log(util::LogLevel::info, "listening for OSC on " + def.bind + ":" + std::to_string(port.number) +
                                  " (receive buffer " + std::to_string(got / 1024) + " KiB)");
  }

  // Waits until the socket is readable, then drains it with recvmmsg: one system call
  // per batch instead of one per datagram, which is what keeps up with a flood.
  void receive(Port& port) {
    port.socket.async_wait(asio::socket_base::wait_read, [this, &port](const asio::error_code& ec) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) {
        keep_draining(port);
        return;
      }
      receive(port);
    });
  }

  // Drains a turn's worth; if the socket still holds more, comes back after whatever else
  // is queued (a post, not a wait: the socket is already readable, so no new readiness
  // would come for the datagrams left in it).
  void keep_draining(Port& port) {
    if (!drain(port)) {
      receive(port);
      return;
    }
    asio::post(io, [this, &port] { keep_draining(port); });
  }

  // True when it stopped after kBatchesPerTurn full batches, with more probably waiting.
  bool drain(Port& port) {
    const int fd = port.socket.native_handle();
    for (int turn = 0; turn < kBatchesPerTurn; ++turn) {
      // Raised before the stamp is taken, lowered once the samples are queued: while it
      // is up, the sim waits, so a datagram stamped before a boundary never misses it.
      busy.store(true, std::memory_order_seq_cst);
      for (std::size_t i = 0; i < kBatch; ++i) {
        batch.iov[i] = iovec{batch.data[i].data(), batch.data[i].size()};
        batch.headers[i] = mmsghdr{};
        batch.headers[i].msg_hdr.msg_name = &batch.from[i];
        batch.headers[i].msg_hdr.msg_namelen = sizeof(sockaddr_in);
        batch.headers[i].msg_hdr.msg_iov = &batch.iov[i];
        batch.headers[i].msg_hdr.msg_iovlen = 1;
        batch.headers[i].msg_hdr.msg_control = batch.control[i].data();
        batch.headers[i].msg_hdr.msg_controllen = batch.control[i].size();
      }
      const int n = recvmmsg(fd, batch.headers.data(), kBatch, MSG_DONTWAIT, nullptr);
      if (n <= 0) {
        busy.store(false, std::memory_order_seq_cst);
        return false;
      }
      const std::int64_t stamp = steady_now_ns();  // every datagram of the batch has arrived by now
      // The kernel's timestamps are CLOCK_REALTIME: each datagram's wait in the socket is
      // measured on that clock and taken off the steady stamp.
      const std::int64_t stamp_realtime = realtime_now_ns();
      for (int i = 0; i < n; ++i) {
        const sockaddr_in& from_addr = batch.from[static_cast<std::size_t>(i)];
        Sender from;
        from.address = ntohl(from_addr.sin_addr.s_addr);
        from.port = ntohs(from_addr.sin_port);
        from.local_port = port.number;
        msghdr& header = batch.headers[static_cast<std::size_t>(i)].msg_hdr;
        const std::int64_t received = stamp - read_control(port, header, stamp_realtime);
        const std::size_t size = batch.headers[static_cast<std::size_t>(i)].msg_len;
        if (callbacks.datagram) {
          callbacks.datagram(batch.data[static_cast<std::size_t>(i)].data(), size, from, stamp, received);
        }
      }
      busy.store(false, std::memory_order_seq_cst);
      if (static_cast<std::size_t>(n) < kBatch) return false;
    }
    return true;
  }

  // Reads one datagram's control messages: adds the kernel's new drops (its count is per
  // socket and only grows, wrapping at 2^32) and returns how long the datagram waited in
  // the kernel before `now_realtime`, ns (0 without a timestamp; never negative, so a
  // step of the wall clock cannot make a datagram arrive after it was read).
  std::int64_t read_control(Port& port, msghdr& header, std::int64_t now_realtime) {
    std::int64_t waited = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&header); c != nullptr; c = CMSG_NXTHDR(&header, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t count = 0;
        std::memcpy(&count, CMSG_DATA(c), sizeof count);
        kernel_dropped.fetch_add(count - port.kernel_dropped, std::memory_order_relaxed);
        port.kernel_dropped = count;
      } else if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec t{};
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        const std::int64_t received = static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
        waited = std::max<std::int64_t>(0, now_realtime - received);
      }
    }
    return waited;
  }

  void arm_timer() {
    timer.expires_after(kTick);
    timer.async_wait([this](const asio::error_code& ec) {
      if (ec) return;
      if (callbacks.tick) callbacks.tick(steady_now_ns());
      arm_timer();
    });
  }

  void send(const Endpoint& to, std::vector<std::uint8_t> bytes, std::uint16_t local_port) {
    asio::post(io, [this, to, local_port, data = std::move(bytes)] {
      asio::ip::udp::socket* socket = &sender;
      for (auto& p : ports) {
        if (p->number == local_port) socket = &p->socket;
      }
      asio::error_code ec;
      socket->send_to(asio::buffer(data), asio::ip::udp::endpoint(asio::ip::address_v4(to.address), to.port), 0, ec);
      if (ec) ++send_failures;
    });
  }

  OscDef def;
  Callbacks callbacks;
  std::atomic<bool>& busy;
  std::atomic<std::uint64_t>& send_failures;
  std::atomic<std::uint64_t>& kernel_dropped;
  asio::io_context io;
  asio::executor_work_guard<asio::io_context::executor_type> work;
  asio::steady_timer timer;
  asio::ip::udp::socket sender;
  std::vector<std::unique_ptr<Port>> ports;
  std::unique_ptr<Batch> batch_storage = std::make_unique<Batch>();
  Batch& batch = *batch_storage;
  std::thread thread;
  mutable std::mutex ports_mutex;
};

UdpListener::UdpListener(const OscDef& def, Callbacks callbacks)
    : impl_(std::make_unique<Impl>(def, std::move(callbacks), busy_, send_failures_, kernel_dropped_)) {}

UdpListener::~UdpListener() { stop(); }

void UdpListener::start() {
  {
    std::lock_guard lock(impl_->ports_mutex);
    impl_->bind_all();
  }
  for (auto& p : impl_->ports) impl_->receive(*p);
  impl_->arm_timer();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

void UdpListener::stop() {
  if (!impl_->thread.joinable()) return;
  impl_->work.reset();
  impl_->io.stop();
  impl_->thread.join();
}

void UdpListener::send(const Endpoint& to, std::vector<std::uint8_t> bytes, std::uint16_t local_port) {
  impl_->send(to, std::move(bytes), local_port);
}

void UdpListener::post(std::function<void()> task) { asio::post(impl_->io, std::move(task)); }

std::vector<std::uint16_t> UdpListener::bound_ports() const {
  std::lock_guard lock(impl_->ports_mutex);
  std::vector<std::uint16_t> out;
  for (const auto& p : impl_->ports) out.push_back(p->number);
  return out;
}

}  // namespace curtain::input
