// Pure Data as a real third-party client: Debian's puredata-core runs a patch
// this test writes, `pd -nogui -batch`, which sends TUIO 1.1 2Dcur frames and then
// /curtain/pointer messages through [oscformat] and [netsend -u -b] to a headless curtain.
// Everything asserted comes from curtain's state file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/headless_run.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kStopAt = 4.0;  // sim seconds: pd is done well before (it runs in logical time)

// Debian's puredata-core installs /usr/bin/puredata and, through update-alternatives,
// /usr/bin/pd.
std::string pd_binary() {
  for (const char* path : {"/usr/bin/pd", "/usr/bin/puredata"}) {
    if (access(path, X_OK) == 0) return path;
  }
  return "";
}

std::string unique(const std::string& name) { return unique_path("pd", name); }

// A Pd patch file, object by object: each box gets the next index, connections name them.
class Patch {
 public:
  int obj(const std::string& text) { return box("obj", text); }
  int msg(const std::string& text) { return box("msg", text); }
  void connect(int from, int outlet, int to, int inlet) {
    lines_ << "#X connect " << from << " " << outlet << " " << to << " " << inlet << ";\n";
  }
  std::string text() const { return "#N canvas 0 0 900 700 12;\n" + boxes_.str() + lines_.str(); }

  // A [metro 20] that, once `trigger`'s `outlet` bangs, counts 0 .. n - 1 out of the
  // returned [moses n]'s left outlet and then bangs its right one; `metro` is for [stop(.
  struct Counter {
    int moses, metro;
  };
  Counter counting_metro(int trigger, int outlet, int n) {
    const int on = msg("1");
    const int metro = obj("metro 20");
    const int value = obj("f");
    const int next = obj("+ 1");
    const int moses = obj("moses " + std::to_string(n));
    connect(trigger, outlet, on, 0);
    connect(on, 0, metro, 0);
    connect(metro, 0, value, 0);
    connect(value, 0, next, 0);
    connect(next, 0, value, 1);
    connect(value, 0, moses, 0);
    return {moses, metro};
  }

 private:
  int box(const char* kind, const std::string& text) {
    boxes_ << "#X " << kind << " " << 20 + 10 * (count_ % 40) << " " << 20 + 25 * count_ << " " << text << ";\n";
    return count_++;
  }
  std::ostringstream boxes_, lines_;
  int count_ = 0;
};

constexpr int kFrames = 60;    // TUIO frames, 20 ms apart in Pd's logical time
constexpr int kPointers = 30;  // /curtain/pointer messages after them

// On [loadbang]: connect [netsend -u -b] to curtain's port; then kFrames TUIO 1.1 2Dcur
// frames (alive 1 2, set for each cursor, fseq), cursor 1 sweeping right across the
// curtain at y 0.4 and cursor 2 left at y 0.6; then an empty alive (both cursors end);
// then kPointers /curtain/pointer "pdhand" messages sweeping right at y 0.5; then
// [; pd quit(. Each OSC message is built by [oscformat -f <types> <address parts>] (the
// session id an int, 'i') and sent as one datagram.
std::string client_patch(int port) {
  Patch p;
  const int load = p.obj("loadbang");
  const int start = p.obj("t b b");
  const int connect = p.msg("connect 127.0.0.1 " + std::to_string(port));
  const int prepend = p.obj("list prepend send");
  const int trim = p.obj("list trim");
  const int net = p.obj("netsend -u -b");
  p.connect(load, 0, start, 0);
  p.connect(start, 1, connect, 0);
  p.connect(connect, 0, net, 0);
  p.connect(prepend, 0, trim, 0);
  p.connect(trim, 0, net, 0);
  auto send = [&](int oscformat) { p.connect(oscformat, 0, prepend, 0); };

  // The TUIO phase: a [metro 20] counting frames 0 .. kFrames - 1.
  const auto [split, metro] = p.counting_metro(start, 0, kFrames);
  // Right to left: alive, set (cursor 1), set (cursor 2), fseq.
  const int order = p.obj("t b f f b");
  p.connect(split, 0, order, 0);
  const int alive = p.msg("list alive 1 2");
  const int alive_fmt = p.obj("oscformat -f sii tuio 2Dcur");
  p.connect(order, 3, alive, 0);
  p.connect(alive, 0, alive_fmt, 0);
  send(alive_fmt);
  const int set_fmt = p.obj("oscformat -f sifffff tuio 2Dcur");
  send(set_fmt);
  // Cursor `id` at x = `x_of_frame` (an [expr] of the frame number $f1) and height `y`.
  auto cursor_set = [&](int outlet, const std::string& x_of_frame, int id, const char* y) {
    const int x = p.obj("expr " + x_of_frame + "/" + std::to_string(kFrames - 1));
    const int set = p.msg("list set " + std::to_string(id) + " \\$1 " + y + " 0 0 0");
    p.connect(order, outlet, x, 0);
    p.connect(x, 0, set, 0);
    p.connect(set, 0, set_fmt, 0);
  };
  cursor_set(2, "0.15+0.7*\\$f1", 1, "0.4");
  cursor_set(1, "0.85-0.7*\\$f1", 2, "0.6");
  const int fseq = p.obj("f 1");
  const int fseq_next = p.obj("+ 1");
  const int fseq_msg = p.msg("list fseq \\$1");
  const int fseq_fmt = p.obj("oscformat -f si tuio 2Dcur");
  p.connect(order, 0, fseq, 0);
  p.connect(fseq, 0, fseq_next, 0);
  p.connect(fseq_next, 0, fseq, 1);
  p.connect(fseq, 0, fseq_msg, 0);
  p.connect(fseq_msg, 0, fseq_fmt, 0);
  send(fseq_fmt);

  // After the last frame, right to left: stop the metro, an empty alive and its fseq (the
  // cursors end), then the pointer phase.
  const int done = p.obj("t b b b b");
  p.connect(split, 1, done, 0);
  const int stop = p.msg("stop");
  p.connect(done, 3, stop, 0);
  p.connect(stop, 0, metro, 0);
  const int none = p.msg("list alive");
  const int none_fmt = p.obj("oscformat -f s tuio 2Dcur");
  p.connect(done, 2, none, 0);
  p.connect(none, 0, none_fmt, 0);
  send(none_fmt);
  const int final_fseq = p.msg("list fseq " + std::to_string(kFrames + 1));
  p.connect(done, 1, final_fseq, 0);
  p.connect(final_fseq, 0, fseq_fmt, 0);

  // The pointer phase: kPointers messages, 20 ms apart, then quit.
  const auto [split2, metro2] = p.counting_metro(done, 0, kPointers);
  const int px = p.obj("expr 0.2+0.6*\\$f1/" + std::to_string(kPointers - 1));
  const int pointer = p.msg("list pdhand \\$1 0.5");
  const int pointer_fmt = p.obj("oscformat -f sff curtain pointer");
  p.connect(split2, 0, px, 0);
  p.connect(px, 0, pointer, 0);
  p.connect(pointer, 0, pointer_fmt, 0);
  send(pointer_fmt);
  const int finish = p.obj("t b b");
  const int stop2 = p.msg("stop");
  const int later = p.obj("delay 100");
  const int quit = p.msg("\\; pd quit");
  p.connect(split2, 1, finish, 0);
  p.connect(finish, 1, stop2, 0);
  p.connect(stop2, 0, metro2, 0);
  p.connect(finish, 0, later, 0);
  p.connect(later, 0, quit, 0);
  return p.text();
}

// curtain headless on a free loopback port, which it returns in `port`. The port was free
// a moment before curtain bound it; other tests on the machine take ports too, and one
// taken in between leaves curtain with no OSC port ("no OSC port could be bound") and
// the datagrams going elsewhere. curtain logs every port it listens on before "curtain
// running: ", so a lost race is seen and tried again on another port.
std::unique_ptr<Background> start_curtain(const std::string& state, int& port) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    port = free_udp_port();
    auto c = start_headless(headless_run_args(port_list(port), state, {"--stop-at", std::to_string(kStopAt)}, {}));
    if (c->wait_for_stderr("listening for OSC on 127.0.0.1:" + std::to_string(port) + " ", 500ms)) return c;
    c->stop(SIGTERM);
  }
  ADD_FAILURE() << "curtain could not bind a free UDP port in 5 attempts";
  return nullptr;
}

// The same run with nothing sent: what the cloth does on its own.
double baseline_displacement() {
  static double value = -1.0;
  if (value < 0) {
    const std::string state = unique("baseline.json");
    int port = 0;
    auto c = start_curtain(state, port);
    if (!c) return 0.0;
    value = state_at_end(*c, state)["mean_displacement"].number();
  }
  return value;
}

TEST(PureData, TuioCursorsAndPointerFromAPatchMoveTheCurtain) {
  const std::string pd = pd_binary();
  ASSERT_FALSE(pd.empty()) << "Pure Data is missing (no /usr/bin/pd): install Debian's puredata-core "
                              "(tools/test installs it through tools/setup --test)";
  const std::string state = unique("pd.json");
  int port = 0;
  auto curtain = start_curtain(state, port);
  ASSERT_TRUE(curtain);
  const std::string patch = unique("client.pd");
  std::ofstream(patch) << client_patch(port);
  // -batch: no audio, no scheduler sleep; logical time runs as fast as the patch allows,
  // and [; pd quit( ends it. -noprefs: a user's Pd preferences cannot change the run.
  const ProcessResult client = run_process({pd, "-nogui", "-batch", "-noprefs", "-stderr", "-open", patch}, 30s);
  ASSERT_FALSE(client.timed_out) << "pd did not quit: " << client.err;
  ASSERT_EQ(client.exit_code, 0) << client.err;
  EXPECT_EQ(client.err.find("error"), std::string::npos) << "pd reported: " << client.err;
  const Json s = state_at_end(*curtain, state);

  EXPECT_EQ(s["sources.by_dialect.tuio"].number(), 2) << "the two session ids; pd said: " << client.err;
  EXPECT_GE(s["sources.by_dialect.pointer"].number(), 1);
  EXPECT_EQ(s["osc.unknown"].number(), 0);
  EXPECT_EQ(s["osc.malformed"].number(), 0);
  EXPECT_EQ(s["osc.late_frames"].number(), 0);
  // 60 frames of 4 messages, the closing alive and fseq, the pointer messages.
  EXPECT_EQ(s["osc.messages"].number(), 4 * kFrames + 2 + kPointers);
  // The two sweeps and the pointer push the cloth well past what it does on its own
  // (measured: 52.6 px against 7.5 px; the e2e bridge tests ask for 20 px more too).
  EXPECT_GT(s["mean_displacement"].number(), baseline_displacement() + 20.0) << "baseline " << baseline_displacement();
}

}  // namespace
}  // namespace curtain::testing
