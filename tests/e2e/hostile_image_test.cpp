// Hostile and heavy images against the real executable: a large valid texture no longer
// makes every /curtain/set stall the server (each set used to decode it in full on the
// main thread), a decompression bomb is refused at start in an instant, and a reload
// naming one is refused in one log line while the server answers on.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "tests/support/headless_run.hpp"
#include "tests/support/image_files.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

const std::string kPython = "/usr/bin/python3";  // python3-liblo is built for Debian's python

std::string unique(const std::string& name) { return unique_path("hostile-images", name); }

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// A python3-liblo client: `sets` times a /curtain/set of render.line_width (2, 1, 2, ...,
// so each one changes it), each followed by a /curtain/status it waits up to 5 s for.
// Prints "answered N".
const char* kSetsThenStatus = R"(
import sys, time, liblo
port, sets = int(sys.argv[1]), int(sys.argv[2])
server = liblo.Server()
replies = []
server.add_method(None, None, lambda path, args: replies.append(path))
target = liblo.Address("127.0.0.1", port)
answered = 0
for i in range(sets):
    server.send(target, "/curtain/set", ("s", "render.line_width"), ("s", "2" if i % 2 == 0 else "1"))
    before = len(replies)
    server.send(target, "/curtain/status")
    give_up = time.monotonic() + 5
    while len(replies) == before and time.monotonic() < give_up:
        server.recv(50)
    answered += len(replies) > before
print("answered", answered)
)";

std::vector<std::string> run_args(int port, const std::string& state, std::vector<std::string> sets) {
  sets.insert(sets.begin(), "control.max_replies_per_s=1000");
  return headless_run_args(port_list(port), state, {"--duration", "600"}, sets);
}

TEST(HostileImages, SettingsDoNotDecodeALargeTextureAgainOrStallTheServer) {
  // 4096 × 4096, the default render.max_image_pixels: stb_image takes about 0.2 s to
  // decode it on this kind of machine, more than sim.max_substeps × h (75 ms), so each
  // set that decoded it dropped sim time.
  const std::string texture = unique("large.png");
  ASSERT_TRUE(write_bytes(texture, png_file({4096, 4096, 2, 8, false}, [](int x, int y, int c) {
                            return c == 0 ? x % 256 : c == 1 ? y % 256 : 128;
                          })));
  const int port = free_udp_port();
  const std::string state = unique("large.json");
  auto curtain =
      start_headless(run_args(port, state, {"render.style=\"textured\"", "render.texture=\"" + texture + "\""}));
  constexpr int kSets = 20;
  const ProcessResult client =
      run_process({kPython, "-c", kSetsThenStatus, std::to_string(port), std::to_string(kSets)}, 120s);
  ASSERT_EQ(client.exit_code, 0) << client.err;
  ProcessResult r;
  const Json j = state_after_sigterm(*curtain, state, &r, 60s);
  EXPECT_NE(client.out.find("answered " + std::to_string(kSets)), std::string::npos) << client.out;
  EXPECT_EQ(count(r.err, ": render.line_width: "), static_cast<std::size_t>(kSets)) << "every set applied\n" << r.err;
  EXPECT_EQ(j["dropped_time_s"].number(), 0.0) << "a set stalled the frame loop\n" << r.err;
}

TEST(HostileImages, ABombIsRefusedAtStartInAnInstantNamingItsKey) {
  // The headers of a 16384 × 16384 progressive JPEG, then its end: stb_image took 14 s
  // and 3.2 GB to call it a valid image. Refused from the header now, before anything
  // is allocated.
  const Bytes real = flat_jpeg(8, 8, Pixel{128, 128, 128}, true);
  Bytes bomb = cut(real, find_bytes(real, "\xff\xda"));
  const std::size_t sof = find_bytes(bomb, "\xff\xc2");
  bomb[sof + 5] = bomb[sof + 7] = 0x40;  // height and width: 16384
  bomb[sof + 6] = bomb[sof + 8] = 0x00;
  bomb.insert(bomb.end(), {0xff, 0xd9});
  const std::string path = unique("bomb.jpg"), cfg = unique("bomb.toml");
  ASSERT_TRUE(write_bytes(path, bomb));
  {
    std::FILE* f = std::fopen(cfg.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "[render]\nbackdrop = \"%s\"\n", path.c_str());
    std::fclose(f);
  }
  const ProcessResult check = run_process({curtain_bin(), "check-config", cfg}, 30s);
  EXPECT_EQ(check.exit_code, 2);
  const std::string reason = cfg + ":2:12: render.backdrop: cannot read image " + path +
                             ": 16384x16384 px is 268,435,456 pixels, more than render.max_image_pixels (16,777,216)";
  EXPECT_NE(check.err.find(reason), std::string::npos) << check.err;
  const ProcessResult run =
      run_process({curtain_bin(), "run", "--headless", "--config", cfg, "--duration", "0.1"}, 30s);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(reason), std::string::npos) << run.err;
}

TEST(HostileImages, AReloadNamingABombIsRefusedInOneLineAndTheServerAnswersOn) {
  const std::string good = unique("good.png"), bomb = unique("bomb.png"), cfg = unique("reload.toml");
  ASSERT_TRUE(write_bytes(good, png_file({64, 48, 2, 8, false}, [](int x, int, int) { return x; })));
  // A PNG header of 16384 × 16384 with a little of its stream: once 5–8 s and 2.1 GB.
  ASSERT_TRUE(write_bytes(bomb, png_with_idat(16384, 16384, zlib_of_zeros(64, 3 * 16384 + 1))));
  const int port = free_udp_port();
  auto write_config = [&](const std::string& backdrop) {
    const std::string tmp = cfg + ".new";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "[render]\nbackdrop = \"%s\"\n[osc]\nports = [%d]\nsynapse_keepalive = \"\"\n[log]\nstatus_s = 0\n",
                 backdrop.c_str(), port);
    std::fclose(f);
    std::rename(tmp.c_str(), cfg.c_str());  // as an editor saves
  };
  write_config(good);
  const std::string state = unique("reload.json");
  // The config file says everything (its reload is the test): no --set to pin a key.
  auto curtain =
      start_headless({curtain_bin(), "run", "--headless", "--config", cfg, "--duration", "600", "--state-out", state});
  write_config(bomb);
  const std::string refused = "changed but is invalid; keeping the running config: " + cfg +
                              ":2:12: render.backdrop: cannot read image " + bomb +
                              ": 16384x16384 px is 268,435,456 pixels";
  ASSERT_TRUE(curtain->wait_for_stderr(refused, 30s));
  // Still answering, a few times over, and the refusal not repeated meanwhile.
  const ProcessResult client = run_process({kPython, "-c", kSetsThenStatus, std::to_string(port), "3"}, 60s);
  EXPECT_NE(client.out.find("answered 3"), std::string::npos) << client.out << client.err;
  const ProcessResult r = curtain->stop(SIGTERM, 60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.err, refused), 1u) << r.err;
}

}  // namespace
}  // namespace curtain::testing
