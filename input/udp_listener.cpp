#include "input/udp_listener.hpp"

#include <array>
#include <chrono>
#include <mutex>
#include <thread>

#include <asio.hpp>
#include <sys/socket.h>

namespace curtain::input {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr std::size_t kReceiveBufferBytes = 65536;  // the largest UDP payload fits
constexpr auto kTick = std::chrono::milliseconds(100);

}  // namespace

struct UdpListener::Impl {
  struct Port {
    std::uint16_t number;
    asio::ip::udp::socket socket;
    asio::ip::udp::endpoint from;
    std::array<std::uint8_t, kReceiveBufferBytes> buffer;
    explicit Port(asio::io_context& io, std::uint16_t n) : number(n), socket(io) {}
  };

  Impl(const OscDef& d, Callbacks c, std::atomic<bool>& b, std::atomic<std::uint64_t>& f)
      : def(d), callbacks(std::move(c)), busy(b), send_failures(f), work(asio::make_work_guard(io)),
        timer(io), sender(io) {}

  void log(int level, const std::string& line) {
    if (callbacks.log) callbacks.log(level, line);
  }

  void bind_all() {
    asio::error_code ec;
    const auto address = asio::ip::make_address_v4(def.bind, ec);
    if (ec) {
      log(2, "osc.bind \"" + def.bind + "\" is not an IPv4 address: OSC input is off");
      return;
    }
    for (int number : def.ports) {
      auto port = std::make_unique<Port>(io, static_cast<std::uint16_t>(number));
      const asio::ip::udp::endpoint at(address, port->number);
      port->socket.open(asio::ip::udp::v4(), ec);
      if (!ec) port->socket.bind(at, ec);
      if (ec) {
        log(1, "cannot listen on " + def.bind + ":" + std::to_string(number) + " (" + ec.message() +
                   "); carrying on without it");
        continue;
      }
      set_receive_buffer(*port);
      ports.push_back(std::move(port));
    }
    sender.open(asio::ip::udp::v4(), ec);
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
    log(0, "listening for OSC on " + def.bind + ":" + std::to_string(port.number) + " (receive buffer " +
               std::to_string(got / 1024) + " KiB)");
  }

  void receive(Port& port) {
    port.socket.async_receive_from(asio::buffer(port.buffer), port.from,
                                   [this, &port](const asio::error_code& ec, std::size_t n) {
                                     if (ec == asio::error::operation_aborted) return;
                                     if (!ec) deliver(port, n);
                                     receive(port);
                                   });
  }

  void deliver(Port& port, std::size_t n) {
    // Raised before the stamp is taken, lowered once the samples are queued: while it is
    // up, the sim waits, so a datagram stamped before a boundary never misses it.
    busy.store(true, std::memory_order_seq_cst);
    const std::int64_t stamp = steady_now_ns();
    Sender from;
    from.address = port.from.address().to_v4().to_uint();
    from.port = port.from.port();
    from.local_port = port.number;
    if (callbacks.datagram) callbacks.datagram(port.buffer.data(), n, from, stamp);
    busy.store(false, std::memory_order_seq_cst);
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
  asio::io_context io;
  asio::executor_work_guard<asio::io_context::executor_type> work;
  asio::steady_timer timer;
  asio::ip::udp::socket sender;
  std::vector<std::unique_ptr<Port>> ports;
  std::thread thread;
  mutable std::mutex ports_mutex;
};

UdpListener::UdpListener(const OscDef& def, Callbacks callbacks)
    : impl_(std::make_unique<Impl>(def, std::move(callbacks), busy_, send_failures_)) {}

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

std::vector<std::uint16_t> UdpListener::bound_ports() const {
  std::lock_guard lock(impl_->ports_mutex);
  std::vector<std::uint16_t> out;
  for (const auto& p : impl_->ports) out.push_back(p->number);
  return out;
}

}  // namespace curtain::input
