// IPv4 addresses and host:port endpoints as the config spells them: each accepted form
// and each edge of what is refused.
#include <gtest/gtest.h>

#include "curtain/input/net_address.hpp"

namespace curtain::input {
namespace {

TEST(NetAddress, DottedQuadsAndLocalhostParseToHostOrder) {
  EXPECT_EQ(parse_ipv4("127.0.0.1"), 0x7f000001u);
  EXPECT_EQ(parse_ipv4("localhost"), 0x7f000001u);
  EXPECT_EQ(parse_ipv4("0.0.0.0"), 0u);
  EXPECT_EQ(parse_ipv4("255.255.255.255"), 0xffffffffu);
  EXPECT_EQ(parse_ipv4("192.168.1.20"), 0xc0a80114u);
  EXPECT_EQ(parse_ipv4("010.001.000.009"), 0x0a010009u) << "three digits, leading zeros decimal";
}

TEST(NetAddress, EveryOtherSpellingOfAnAddressIsRefused) {
  for (const char* text :
       {"", "localhost2", "Localhost", "1.2.3", "1.2.3.4.5", "1.2.3.", ".1.2.3", "1..2.3", "256.0.0.1", "1.2.3.256",
        "0001.2.3.4", "1.2.3.0004", "1.2.3.4 ", " 1.2.3.4", "1,2.3.4", "-1.2.3.4", "1.2.3.x", "1.2.3.4:5"}) {
    EXPECT_FALSE(parse_ipv4(text).has_value()) << '"' << text << '"';
  }
}

TEST(NetAddress, AnEndpointIsAnAddressAndAPortFrom1To65535) {
  const auto e = parse_endpoint("10.0.0.2:9000");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->address, 0x0a000002u);
  EXPECT_EQ(e->port, 9000);
  EXPECT_EQ(parse_endpoint("localhost:1")->port, 1);
  EXPECT_EQ(parse_endpoint("1.2.3.4:65535")->port, 65535);
  for (const char* text : {"1.2.3.4", "1.2.3.4:", "1.2.3.4:0", "1.2.3.4:65536", "1.2.3.4:99999999999", "1.2.3.4:80x",
                           "1.2.3.4:-1", "1.2.3:80", ":80", "host:80"}) {
    EXPECT_FALSE(parse_endpoint(text).has_value()) << '"' << text << '"';
  }
}

TEST(NetAddress, FormatsHostOrderAsADottedQuad) {
  EXPECT_EQ(format_ipv4(0x7f000001u), "127.0.0.1");
  EXPECT_EQ(format_ipv4(0xc0a80114u), "192.168.1.20");
  EXPECT_EQ(format_ipv4(0xffffffffu), "255.255.255.255");
  EXPECT_EQ(format_ipv4(0u), "0.0.0.0");
}

}  // namespace
}  // namespace curtain::input
