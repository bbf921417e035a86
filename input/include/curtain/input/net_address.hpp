// IPv4 addresses and "host:port" endpoints as the config spells them. No sockets here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace curtain::input {

// Host-order IPv4 address of dotted-quad text; "localhost" is 127.0.0.1.
std::optional<std::uint32_t> parse_ipv4(std::string_view text);

struct Endpoint {
  std::uint32_t address = 0;  // host order
  std::uint16_t port = 0;
};

// "host:port" with an IPv4 host and a port in 1..65535.
std::optional<Endpoint> parse_endpoint(std::string_view text);

// Where a datagram came from, and which of our ports it reached.
struct Sender {
  std::uint32_t address = 0;  // IPv4, host order
  std::uint16_t port = 0;
  std::uint16_t local_port = 0;
};

std::string format_ipv4(std::uint32_t address);

}  // namespace curtain::input
