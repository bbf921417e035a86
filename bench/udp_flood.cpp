// Floods a curtain port with KinectV2-OSC joint messages from a second process, as fast
// as the socket takes them, for a number of seconds; prints how many it sent. With the
// state file's osc.datagrams this gives the loss (tools/flood_loss.sh).
//   curtain_udp_flood PORT SECONDS [RATE_PER_S]   (RATE 0 = as fast as possible)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include <oscpack/osc/OscOutboundPacketStream.h>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PORT SECONDS [RATE_PER_S]\n", argv[0]);
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const double seconds = std::atof(argv[2]);
  const double rate = argc > 3 ? std::atof(argv[3]) : 0.0;
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Eight bodies' right hands, so the source table and the filters do real work.
  std::vector<std::vector<char>> messages;
  for (int body = 0; body < 8; ++body) {
    std::vector<char> buffer(256);
    osc::OutboundPacketStream p(buffer.data(), buffer.size());
    const std::string address = "/bodies/7205759403792" + std::to_string(8000 + body) + "/joints/HandRight";
    p << osc::BeginMessage(address.c_str()) << 0.1f * static_cast<float>(body) << 0.2f << 2.0f << "Tracked"
      << osc::EndMessage;
    buffer.resize(p.Size());
    messages.push_back(buffer);
  }
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  unsigned long long sent = 0, failed = 0;
  while (std::chrono::steady_clock::now() < end) {
    for (const auto& m : messages) {
      if (sendto(fd, m.data(), m.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) < 0) {
        ++failed;
      } else {
        ++sent;
      }
    }
    if (rate > 0) {
      const auto due = start + std::chrono::duration<double>(static_cast<double>(sent) / rate);
      std::this_thread::sleep_until(due);
    }
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("sent=%llu failed=%llu seconds=%.3f rate=%.0f/s\n", sent, failed, took, static_cast<double>(sent) / took);
  close(fd);
  return 0;
}
