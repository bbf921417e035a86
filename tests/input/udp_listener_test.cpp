// The network thread's turns: a socket that stays full is read a bounded number of
// datagrams at a time, so work posted to the thread (settings, sends, the stop) runs
// between turns instead of waiting for the flood to end.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <future>
#include <optional>

#include "curtain/input/udp_listener.hpp"

namespace curtain::input {
namespace {

// A UDP socket on loopback: an unused port to hand the listener, then the sender.
struct LoopbackSocket {
  LoopbackSocket() : fd(socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  }
  ~LoopbackSocket() { close(fd); }
  std::uint16_t port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  void send_to(std::uint16_t port, int count) const {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(port);
    const char byte = 'x';
    for (int k = 0; k < count; ++k) sendto(fd, &byte, 1, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  int fd;
};

std::uint16_t unused_port() { return LoopbackSocket().port(); }

// 32 datagrams per recvmmsg, 8 of those per turn: a task posted during a turn runs after
// its 256 datagrams, while the socket still holds more.
TEST(UdpListenerTurns, AFullSocketIsReadTwoHundredAndFiftySixDatagramsATurn) {
  constexpr int kPerTurn = 256;
  constexpr int kQueued = kPerTurn + 8;  // more than a turn, and few enough for a default receive buffer
  OscDef def;
  def.ports = {unused_port()};
  def.receive_buffer = 212992;  // what Linux lets a user ask for by default: room for about 500 such datagrams
  std::promise<void> first_seen, all_sent, task_ran, all_read;
  std::shared_future<void> all_sent_future = all_sent.get_future().share();
  int seen = 0;
  std::optional<int> seen_when_task_ran;
  UdpListener* self = nullptr;
  UdpListener::Callbacks callbacks;
  callbacks.datagram = [&](const std::uint8_t*, std::size_t, const Sender&, std::int64_t, std::int64_t) {
    ++seen;
    if (seen == 1) {  // hold the thread until the socket holds the rest
      first_seen.set_value();
      all_sent_future.wait_for(std::chrono::seconds(10));  // bounded, so a failed test still ends
    } else if (seen == 2) {                                // the first of the next turn: post behind it
      self->post([&] {
        seen_when_task_ran = seen;
        task_ran.set_value();
      });
    }
    if (seen == 1 + kQueued) all_read.set_value();
  };
  UdpListener listener(def, callbacks);
  self = &listener;
  listener.start();
  ASSERT_EQ(listener.bound_ports().size(), 1u);
  const LoopbackSocket sender;
  sender.send_to(static_cast<std::uint16_t>(def.ports[0]), 1);
  ASSERT_EQ(first_seen.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready);
  sender.send_to(static_cast<std::uint16_t>(def.ports[0]), kQueued);
  all_sent.set_value();
  ASSERT_EQ(task_ran.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready);
  EXPECT_EQ(all_read.get_future().wait_for(std::chrono::seconds(10)), std::future_status::ready)
      << "the rest after the task";
  listener.stop();
  EXPECT_EQ(listener.kernel_dropped(), 0u);
  EXPECT_EQ(seen_when_task_ran, 1 + kPerTurn) << "the turn after the first datagram read " << kPerTurn;
}

}  // namespace
}  // namespace curtain::input
