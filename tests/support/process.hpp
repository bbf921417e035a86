// Running programs from tests: curtain itself and the outside clients (oscsend, python3,
// tcpdump), with a timeout so a test can never hang.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace curtain::testing {

struct ProcessResult {
  int exit_code = -1;   // -1 when killed by the timeout
  int term_signal = 0;  // the signal that ended it, if any
  std::string out;
  std::string err;
  bool timed_out = false;
};

// Runs argv to completion (or kills it after `timeout`), capturing stdout and stderr.
ProcessResult run_process(const std::vector<std::string>& argv,
                          std::chrono::milliseconds timeout = std::chrono::seconds(60));

// A process running in the background; killed (SIGKILL) when destroyed if still running.
class Background {
 public:
  explicit Background(const std::vector<std::string>& argv);
  // The same with its stdout on `stdout_fd` (say a pipe the test holds and never reads)
  // instead of a file; out of wait() is then empty.
  Background(const std::vector<std::string>& argv, int stdout_fd);
  ~Background();
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  int pid() const { return pid_; }
  // Sends `sig` and waits for the exit; returns the result with captured output.
  ProcessResult stop(int sig, std::chrono::milliseconds timeout = std::chrono::seconds(30));
  // Waits for a normal exit.
  ProcessResult wait(std::chrono::milliseconds timeout = std::chrono::seconds(60));
  // Waits until the process has written `text` to stderr (an event, not a fixed sleep).
  // False if it exits or `timeout` passes first.
  bool wait_for_stderr(const std::string& text, std::chrono::milliseconds timeout = std::chrono::seconds(30));
  // What it has written to stdout so far (with the file constructor).
  std::string out_so_far() const;

 private:
  int pid_ = -1;
  std::string out_path_, err_path_;
  bool done_ = false;
};

// A pipe filled to the brim whose read end the test keeps and never reads: a process
// given the write end as its stdout (Background(argv, write_end())) blocks on its first
// write, as under a shell pipe whose reader stopped.
class BlockedPipe {
 public:
  BlockedPipe();
  ~BlockedPipe();
  BlockedPipe(const BlockedPipe&) = delete;
  BlockedPipe& operator=(const BlockedPipe&) = delete;
  int write_end() const { return fds_[1]; }
  // Once the child has its copy: the test keeps only the read end.
  void close_write_end();

 private:
  int fds_[2] = {-1, -1};
};

// The contents of a file, or "" if it cannot be read.
std::string read_file(const std::string& path);
// A directory under the test temp root, of this process alone (NAME-PID), emptied on the
// process's first use of it (an earlier process with the same pid may have left files).
std::string temp_dir(const std::string& name);
// A UDP port on 127.0.0.1 that was free a moment ago, below the ephemeral range (no socket
// bound to port 0 can take it before the caller binds it).
int free_udp_port();
// For a live test's failure message: every socket on this machine bound to one of
// `ports` (/proc/net/udp), with the bytes waiting in its receive queue, the datagrams the
// kernel dropped at it, and the process holding it; or that none is bound. It tells
// "never reached the socket" from "reached it and was never read".
std::string udp_port_report(const std::vector<int>& ports);
// A fresh path in temp_dir(dir): NAME-PID-N, N counting up within this process.
std::string unique_path(const std::string& dir, const std::string& name);
// Path of the curtain executable under test: CURTAIN_TEST_BIN when set (tools/test runs
// the e2e tests against the ThreadSanitizer build of curtain that way), else the one this
// build made.
std::string curtain_bin();
// How much slower than a Release build the curtain under test runs: CURTAIN_TEST_SLOWDOWN
// (1 to 100; tools/test sets 5 for the sanitizer build), else 1. A test's bound on how soon
// curtain must stop or answer is multiplied by it; nothing else is.
double slowdown();

}  // namespace curtain::testing
