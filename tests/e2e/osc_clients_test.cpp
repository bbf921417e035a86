// OSC clients as people write them, none of them ours, live over UDP into the curtain
// executable: liblo's oscsend with each type letter, python3-liblo with Python's own
// numbers, Pd with packOSC (Debian's pd-osc), and four npm libraries on node (osc.js and
// osc-min send every number as a float, node-osc and osc-js a whole one as an int). Each plain call is understood
// (docs/bridges.md, "Numbers as sent"); a wrong form is logged once at the default level, then rate-bounded; a status
// reply goes where the client listens. And a TUIO cursor held still for 30 s in the
// reference server's framing, replayed from a recording so the test takes seconds.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "curtain/pcap/pcap_file.hpp"
#include "tests/support/bridge_emulators.hpp"
#include "tests/support/headless_run.hpp"
#include "tests/support/json.hpp"
#include "tests/support/process.hpp"

namespace curtain::testing {
namespace {

using namespace std::chrono_literals;

const std::string kPython = "/usr/bin/python3";  // python3-liblo is built for Debian's python
// Each client's last message: a setting whose log line says everything before it was read
// (one socket, in order), so the test stops curtain on an event, not after a sleep.
const std::string kDone = "pointer.force_scale: 1.0 -> 0.75";

std::string unique(const std::string& name) { return unique_path("clients", name); }

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// curtain run, headless, at the default log level, until the test stops it. A stalled
// frame (TSan on a loaded machine) catches up rather than dropping time, so every message
// takes effect in the sim time its arrival says.
std::unique_ptr<Background> start_curtain(int port, const std::string& state) {
  return start_headless(headless_run_args(port_list(port), state, {"--stop-at", "120"}, {"sim.max_substeps=1000"}));
}

// Waits for the client's last message to take effect, then stops curtain.
Json finish(Background& curtain, const std::string& state, ProcessResult& r) {
  EXPECT_TRUE(curtain.wait_for_stderr(kDone, 30s)) << "the client's last message never arrived";
  return state_after_sigterm(curtain, state, &r);
}

ProcessResult oscsend(int port, std::vector<std::string> args) {
  args.insert(args.begin(), {"oscsend", "127.0.0.1", std::to_string(port)});
  return run_process(args, 20s);
}

// ---- liblo's oscsend, one type letter at a time ------------------------------------------

TEST(OscClients, OscsendWithEachTypeLetterIsUnderstood) {
  const int port = free_udp_port();
  const std::string state = unique("oscsend.json");
  auto c = start_curtain(port, state);
  const std::vector<std::vector<std::string>> sends = {
      {"/curtain/pointer", "sii", "ints", "0", "1"},              // x = 0: the image's edge
      {"/curtain/pointer", "sfff", "floats", "0.5", "0.5", "1"},  // the action as a float
      {"/curtain/pointer", "sddh", "doubles", "0.25", "0.75", "2"},
      {"/curtain/pointer", "shhi", "int64s", "1", "0", "0"},
      {"/righthand_pos_screen", "ffi", "320", "240", "1500"},  // Synapse-style, whole mm
      {"/curtain/gravity", "F"},
      {"/curtain/set", "sd", "osc.max_datagram", "4096"},
      {"/curtain/set", "sT", "tear.enabled"},  // already on: nothing changes, nothing refused
      {"/curtain/gravity", "s", "on"},         // a wrong control form
      {"/curtain/set", "sf", "pointer.force_scale", "0.75"},
  };
  for (const auto& s : sends) ASSERT_EQ(oscsend(port, s).exit_code, 0) << s[0];
  ProcessResult r;
  const Json j = finish(*c, state, r);
  EXPECT_EQ(j["sources.by_dialect.pointer"].number(), 4) << r.err;
  EXPECT_EQ(j["sources.by_dialect.synapse"].number(), 1) << r.err;
  EXPECT_FALSE(j["gravity_enabled"].boolean());
  EXPECT_NE(r.err.find("osc.max_datagram: 8192 -> 4096"), std::string::npos) << r.err;
  EXPECT_EQ(count(r.err, "rejected:"), 0u) << r.err;
  EXPECT_EQ(j["osc.unknown"].number(), 1);
  EXPECT_EQ(j["osc.unknown_by_dialect.control"].number(), 1);
  EXPECT_EQ(count(r.err, "refused /curtain/gravity ,s from 127.0.0.1:"), 1u) << r.err;
  EXPECT_NE(r.err.find("/curtain/gravity takes one on/off value: T or F, or a number (0 off; i, f, d or h); counted "
                       "in osc.unknown_by_dialect.control"),
            std::string::npos)
      << r.err;
}

// ---- python3-liblo: Python's ints and floats, and the log of a wrong form ------------------

// One liblo address, so one socket and one source port: a TUIO frame (its zero velocities
// ints, one session id a float), pointers, and 50 wrong forms.
const char* const kPythonClient = R"(
import sys, liblo
to = liblo.Address("127.0.0.1", int(sys.argv[1]), liblo.UDP)
liblo.send(to, "/curtain/pointer", "py", 0, 1)
liblo.send(to, "/curtain/pointer", "py2", 0.5, 0.5, 1.0)
liblo.send(to, "/curtain/pointer", "py3", ("d", 0.5), ("h", 1), ("h", 1))
b = liblo.Bundle()
b.add(liblo.Message("/tuio/2Dcur", "alive", 1, ("f", 2.0)))
b.add(liblo.Message("/tuio/2Dcur", "set", 1, 0.5, 0.5, 0, 0, 0))
b.add(liblo.Message("/tuio/2Dcur", "set", ("f", 2.0), 0.25, 0.5, 0, 0, 0))
b.add(liblo.Message("/tuio/2Dcur", "fseq", 1))
liblo.send(to, b)
liblo.send(to, "/curtain/gravity", False)
for i in range(50):
    liblo.send(to, "/curtain/pointer", "bad", "x", "y")
liblo.send(to, "/curtain/set", "pointer.force_scale", 0.75)
)";

TEST(OscClients, PythonLibloIsUnderstoodAndAWrongFormIsLoggedOnceThenRateBounded) {
  const int port = free_udp_port();
  const std::string state = unique("pyliblo.json");
  auto c = start_curtain(port, state);
  const ProcessResult client = run_process({kPython, "-c", kPythonClient, std::to_string(port)}, 30s);
  ASSERT_EQ(client.exit_code, 0) << client.err;
  ProcessResult r;
  const Json j = finish(*c, state, r);
  EXPECT_EQ(j["sources.by_dialect.pointer"].number(), 3) << r.err;
  EXPECT_EQ(j["sources.by_dialect.tuio"].number(), 2) << r.err;
  EXPECT_FALSE(j["gravity_enabled"].boolean());
  EXPECT_EQ(j["osc.unknown_by_dialect.pointer"].number(), 50);
  // Once at the default level, with the form and the counter; then one summary (at most
  // one a minute; here at the exit), not 50 lines.
  EXPECT_EQ(count(r.err, "refused /curtain/pointer ,sss from 127.0.0.1:"), 1u) << r.err;
  EXPECT_NE(r.err.find("/curtain/pointer takes ,s id, x y [action]; x, y as i, f, d or h; action 0, 1 or 2; counted in "
                       "osc.unknown_by_dialect.pointer"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(count(r.err, "refused 49 more message(s) from 127.0.0.1:"), 1u) << r.err;
  EXPECT_EQ(count(r.err, "refused"), 2u) << r.err;
}

// ---- Pd with packOSC ---------------------------------------------------------------------

std::string pd_binary() {
  for (const char* path : {"/usr/bin/pd", "/usr/bin/puredata"}) {
    if (access(path, X_OK) == 0) return path;
  }
  return "";
}

const std::string kPackOsc = "/usr/lib/pd/extra/osc";  // Debian's pd-osc

// On [loadbang]: [netsend -u -b] connects to curtain; then, in order, packOSC's plain
// [send( messages (it guesses each type: a whole number 'i', else 'f') and [sendtyped( ones
// (the types forced); each datagram packOSC makes goes out through netsend; then
// [; pd quit(.
std::string packosc_patch(int port) {
  std::vector<std::string> messages = {
      "send /curtain/pointer pdhand 0 1",                     // ,sii: x = 0 at the edge
      "send /curtain/pointer pdhand2 0.5 0.5 1",              // ,sffi
      "sendtyped /curtain/pointer sfff pdhand3 0.25 0.75 2",  // the action as a float
      "sendtyped /curtain/gravity F",
      "sendtyped /curtain/set sf osc.max_datagram 4096",  // an integer key from a float
      "send /curtain/set pointer.force_scale 0.75",
  };
  std::ostringstream boxes, lines;
  int n = 0;
  auto box = [&](const char* kind, const std::string& text) {
    boxes << "#X " << kind << " 20 " << 20 + 25 * n << " " << text << ";\n";
    return n++;
  };
  const int load = box("obj", "loadbang");
  std::string outlets;
  for (std::size_t k = 0; k < messages.size() + 2; ++k) outlets += " b";
  const int order = box("obj", "t" + outlets);  // right to left: connect, messages, quit
  const int pack = box("obj", "packOSC");
  const int prepend = box("obj", "list prepend send");
  const int trim = box("obj", "list trim");
  const int net = box("obj", "netsend -u -b");
  const int connect = box("msg", "connect 127.0.0.1 " + std::to_string(port));
  const int quit = box("msg", "\\; pd quit");  // escaped: a bare ';' would end the box
  lines << "#X connect " << load << " 0 " << order << " 0;\n";
  const int last = static_cast<int>(messages.size()) + 1;
  lines << "#X connect " << order << " " << last << " " << connect << " 0;\n";
  lines << "#X connect " << connect << " 0 " << net << " 0;\n";
  for (std::size_t k = 0; k < messages.size(); ++k) {
    const int m = box("msg", messages[k]);
    lines << "#X connect " << order << " " << last - 1 - static_cast<int>(k) << " " << m << " 0;\n";
    lines << "#X connect " << m << " 0 " << pack << " 0;\n";
  }
  lines << "#X connect " << order << " 0 " << quit << " 0;\n";
  lines << "#X connect " << pack << " 0 " << prepend << " 0;\n";
  lines << "#X connect " << prepend << " 0 " << trim << " 0;\n";
  lines << "#X connect " << trim << " 0 " << net << " 0;\n";
  return "#N canvas 0 0 900 700 12;\n" + boxes.str() + lines.str();
}

TEST(OscClients, PdPackOscIsUnderstood) {
  const std::string pd = pd_binary();
  // Debian packages tools/setup --test installs: missing is a broken setup, not a skip.
  ASSERT_FALSE(pd.empty()) << "Pure Data is missing: install Debian's puredata-core (tools/setup --test)";
  ASSERT_EQ(access((kPackOsc + "/packOSC.pd_linux").c_str(), R_OK), 0)
      << "packOSC is missing: install Debian's pd-osc (tools/setup --test)";
  const int port = free_udp_port();
  const std::string state = unique("packosc.json"), patch = unique("packosc.pd");
  std::ofstream(patch) << packosc_patch(port);
  auto c = start_curtain(port, state);
  const ProcessResult client =
      run_process({pd, "-nogui", "-batch", "-noprefs", "-stderr", "-path", kPackOsc, "-open", patch}, 30s);
  ASSERT_EQ(client.exit_code, 0) << client.err;
  ProcessResult r;
  const Json j = finish(*c, state, r);
  EXPECT_EQ(j["sources.by_dialect.pointer"].number(), 3) << "pd said: " << client.err << "\n" << r.err;
  EXPECT_FALSE(j["gravity_enabled"].boolean());
  EXPECT_NE(r.err.find("osc.max_datagram: 8192 -> 4096"), std::string::npos) << r.err;
  EXPECT_EQ(j["osc.unknown"].number(), 0) << r.err;
}

// ---- npm's OSC libraries, on node --------------------------------------------------------

const std::string kNpmDir = std::string(CURTAIN_SOURCE_DIR) + "/tests/npm";

bool node_and_npm_installed() { return run_process({"sh", "-c", "command -v node && command -v npm"}).exit_code == 0; }

// tools/setup runs `npm ci` there; a run without it gets the same here, once (a lock, as
// the four parameters may run at the same time). Only a registry out of reach is a skip.
std::string npm_client_missing(const std::string& library) {
  const std::string lib = kNpmDir + "/node_modules/" + library + "/package.json";
  if (access(lib.c_str(), R_OK) == 0) return "";
  const ProcessResult ci = run_process({"flock", "/tmp/curtain-tests-npm-ci.lock", "sh", "-c",
                                        "test -r '" + lib + "' || npm ci --prefix '" + kNpmDir +
                                            "' --no-audit --no-fund --omit=optional --ignore-scripts"},
                                       180s);
  if (access(lib.c_str(), R_OK) == 0) return "";
  return "npm ci in tests/npm could not install " + library + " (no registry?): " + ci.err.substr(0, 400);
}

class NpmClients : public ::testing::TestWithParam<const char*> {};

// tests/npm/plain_calls.mjs sends eleven ordinary messages with the library's plain calls
// (pointers at the edge and with an action, gravity off, two settings, a reset, Synapse,
// KinectV2-OSC, OSCeleton, a TUIO frame): each library types the same numbers its own way,
// and every message is understood.
TEST_P(NpmClients, ElevenOrdinaryMessagesFromPlainCallsAreAllUnderstood) {
  const std::string library = GetParam();
  ASSERT_TRUE(node_and_npm_installed())
      << "node or npm is missing: install Debian's nodejs and npm (tools/setup --test)";
  const std::string missing = npm_client_missing(library);
  if (!missing.empty()) GTEST_SKIP() << missing;
  const int port = free_udp_port();
  const std::string state = unique(library + ".json");
  auto c = start_curtain(port, state);
  const ProcessResult client = run_process({"node", kNpmDir + "/plain_calls.mjs", library, std::to_string(port)}, 30s);
  ASSERT_EQ(client.exit_code, 0) << client.err;
  ProcessResult r;
  const Json j = finish(*c, state, r);
  EXPECT_EQ(j["osc.unknown"].number(), 0) << r.err;
  EXPECT_EQ(count(r.err, "refused"), 0u) << r.err;
  EXPECT_EQ(count(r.err, "rejected:"), 0u) << r.err;
  EXPECT_EQ(j["sources.by_dialect.pointer"].number(), 3) << r.err;
  EXPECT_EQ(j["sources.by_dialect.synapse"].number(), 1) << r.err;
  EXPECT_EQ(j["sources.by_dialect.kinectv2"].number(), 1) << r.err;
  EXPECT_EQ(j["sources.by_dialect.osceleton"].number(), 1) << r.err;
  EXPECT_EQ(j["sources.by_dialect.tuio"].number(), 2) << r.err;
  EXPECT_FALSE(j["gravity_enabled"].boolean());
  EXPECT_NE(r.err.find("sim.iterations: 3 -> 5"), std::string::npos) << "an integer key from the number sent\n"
                                                                     << r.err;
  EXPECT_EQ(j["resets"].number(), 1);
}

INSTANTIATE_TEST_SUITE_P(Libraries, NpmClients, ::testing::Values("osc", "node-osc", "osc-js", "osc-min"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string name = p.param;
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

// ---- replies where the client listens -----------------------------------------------------

// oscdump listening on its own port while oscsend sends from another: the reply reaches
// oscdump, first at the port the request names, then at control.reply_port.
TEST(OscClients, AStatusReplyGoesToThePortTheClientListensOn) {
  const int port = free_udp_port(), named = free_udp_port(), configured = free_udp_port();
  const std::string state = unique("reply.json"), dump_named = unique("named.txt"), dump_conf = unique("conf.txt");
  auto c = start_curtain(port, state);
  Background named_dump({"sh", "-c", "exec oscdump -L " + std::to_string(named) + " > " + dump_named});
  Background conf_dump({"sh", "-c", "exec oscdump -L " + std::to_string(configured) + " > " + dump_conf});
  auto arrived = [](const std::string& path) {
    for (auto give_up = std::chrono::steady_clock::now() + 2s; std::chrono::steady_clock::now() < give_up;
         std::this_thread::sleep_for(20ms)) {
      if (read_file(path).find("/curtain/status ffiiifs") != std::string::npos) return true;
    }
    return false;
  };
  // oscdump binds in a moment; a request is repeated until its reply arrives.
  bool got = false;
  for (int k = 0; k < 10 && !got; ++k) {
    ASSERT_EQ(oscsend(port, {"/curtain/status", "i", std::to_string(named)}).exit_code, 0);
    got = arrived(dump_named);
  }
  EXPECT_TRUE(got) << "no reply at the named port";
  ASSERT_EQ(oscsend(port, {"/curtain/set", "si", "control.reply_port", std::to_string(configured)}).exit_code, 0);
  ASSERT_TRUE(c->wait_for_stderr("control.reply_port: 0 -> " + std::to_string(configured)));
  got = false;
  for (int k = 0; k < 10 && !got; ++k) {
    ASSERT_EQ(oscsend(port, {"/curtain/status"}).exit_code, 0);
    got = arrived(dump_conf);
  }
  EXPECT_TRUE(got) << "no reply at control.reply_port";
  ASSERT_EQ(oscsend(port, {"/curtain/set", "sf", "pointer.force_scale", "0.75"}).exit_code, 0);
  ProcessResult r;
  const Json j = finish(*c, state, r);
  EXPECT_GE(j["control.replies"].number(), 2);
  named_dump.stop(SIGTERM);
  conf_dump.stop(SIGTERM);
}

// ---- a TUIO finger held still, replayed ---------------------------------------------------

// Five fingers land (one per frame at 30 Hz, in TuioServer's framing: a set only for what
// moved), are held still for 30 s (TuioServer sends nothing), and lift (an empty alive
// list). Written as a recording and replayed, so the 30 s take a moment: five enters, no
// leave while they are held, five leaves when they lift.
TEST(HeldCursorReplay, FiveFingersHeldStillThirtySecondsEnterOnceAndLeaveWhenLifted) {
  const std::string pcap = unique("held.pcap"), held = unique("held.json"), lifted = unique("lifted.json");
  {
    pcap::PcapWriter w;
    std::string error;
    ASSERT_TRUE(w.open(pcap, error)) << error;
    const std::int64_t start = 1'700'000'000'000'000'000;
    auto write = [&](std::int64_t at, const Datagram& d) {
      w.write(pcap::UdpDatagram{start + at, 0x7f000001, 50000, 0x7f000001, 3333, d});
    };
    std::vector<std::int32_t> alive;
    for (std::int32_t k = 1; k <= 5; ++k) {
      alive.push_back(k);
      write(k * 33'333'333, tuio_cursors(alive, {{k, 0.15f * static_cast<float>(k), 0.4f}}, k));
    }
    write(31'000'000'000, tuio_cursors({}, {}, 6));
  }
  const ProcessResult a = run_process({curtain_bin(), "replay", pcap, "--stop-at", "30.5", "--state-out", held}, 120s);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const Json h = Json::parse(read_file(held));
  EXPECT_EQ(h["sources.appearances_by_dialect.tuio"].number(), 5);
  EXPECT_EQ(h["sources.active_by_dialect.tuio"].number(), 5) << "held for 30 s, none has left";
  const ProcessResult b = run_process({curtain_bin(), "replay", pcap, "--state-out", lifted}, 120s);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Json l = Json::parse(read_file(lifted));
  EXPECT_EQ(l["sources.appearances_by_dialect.tuio"].number(), 5) << "no re-entry";
  EXPECT_EQ(l["sources.active"].number(), 0) << "the empty alive list ended them";
}

}  // namespace
}  // namespace curtain::testing
