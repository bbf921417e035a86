#include "tests/support/process.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace curtain::testing {

namespace {

std::string unique_path(const std::string& stem) {
  static std::atomic<int> counter{0};  // tests start processes from more than one thread
  return temp_dir("proc") + "/" + stem + "." + std::to_string(getpid()) + "." + std::to_string(counter++);
}

// `stdout_fd` >= 0: the child's stdout is that descriptor instead of `out_path`.
int spawn(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path,
          int stdout_fd = -1) {
  // The files are emptied here, before the fork, not in the child: a path can name a file
  // left by an earlier process with the same pid (pids wrap at pid_max, and the temp root
  // outlives a ctest run), and a parent that looked at it before the child truncated it
  // read that process's "curtain running" and sent to a port nothing was bound to yet.
  const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  auto close_both = [&] {
    if (out >= 0) close(out);
    if (err >= 0) close(err);
  };
  if (out < 0 || err < 0) {
    close_both();
    throw std::runtime_error("cannot create " + out_path + " or " + err_path);
  }
  const pid_t pid = fork();
  if (pid < 0) {
    close_both();
    throw std::runtime_error("fork failed");
  }
  if (pid == 0) {
    // Unblock what a parent test binary may have blocked, and start a new group.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    setpgid(0, 0);
    const int in = open("/dev/null", O_RDONLY);
    dup2(in, 0);
    dup2(stdout_fd >= 0 ? stdout_fd : out, 1);
    dup2(err, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
  close_both();
  return pid;
}

bool wait_for(int pid, std::chrono::milliseconds timeout, int& status) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return true;
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void fill(ProcessResult& r, int status) {
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.term_signal = WTERMSIG(status);
}

}  // namespace

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_dir(const std::string& name) {
  const char* root = std::getenv("CURTAIN_TEST_TMP");
  std::string base = root ? root : "/tmp/curtain-tests";
  mkdir(base.c_str(), 0755);
  // One directory per test process: ctest runs the cases of one suite in parallel
  // processes, and two of them writing the same file made SweepSettle's plot flaky.
  std::string dir = base + "/" + name + "-" + std::to_string(getpid());
  // Emptied on this process's first use: whatever is in it was left by an earlier process
  // with the same pid (pids wrap at pid_max; the root outlives a run), and a test waiting
  // for a file to say something must not read what that process's file said.
  static std::mutex mutex;
  static std::set<std::string> prepared;
  std::lock_guard lock(mutex);
  if (prepared.insert(dir).second) {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  mkdir(dir.c_str(), 0755);
  return dir;
}

ProcessResult run_process(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  ProcessResult r;
  const std::string out = unique_path("out"), err = unique_path("err");
  const int pid = spawn(argv, out, err);
  int status = 0;
  if (!wait_for(pid, timeout, status)) {
    kill(-pid, SIGKILL);
    waitpid(pid, &status, 0);
    r.timed_out = true;
  }
  fill(r, status);
  r.out = read_file(out);
  r.err = read_file(err);
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

Background::Background(const std::vector<std::string>& argv)
    : out_path_(unique_path("bg-out")), err_path_(unique_path("bg-err")) {
  pid_ = spawn(argv, out_path_, err_path_);
}

Background::Background(const std::vector<std::string>& argv, int stdout_fd)
    : out_path_(unique_path("bg-out")), err_path_(unique_path("bg-err")) {
  pid_ = spawn(argv, out_path_, err_path_, stdout_fd);
}

Background::~Background() {
  if (!done_ && pid_ > 0) {
    kill(-pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

ProcessResult Background::wait(std::chrono::milliseconds timeout) {
  ProcessResult r;
  int status = 0;
  if (!wait_for(pid_, timeout, status)) {
    kill(-pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    r.timed_out = true;
  }
  done_ = true;
  fill(r, status);
  r.out = read_file(out_path_);
  r.err = read_file(err_path_);
  return r;
}

bool Background::wait_for_stderr(const std::string& text, std::chrono::milliseconds timeout) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < give_up) {
    if (read_file(err_path_).find(text) != std::string::npos) return true;
    siginfo_t info{};
    if (done_ || waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid != 0) {
      // Exited (or gone): one last look at what it wrote.
      return read_file(err_path_).find(text) != std::string::npos;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string Background::out_so_far() const { return read_file(out_path_); }

BlockedPipe::BlockedPipe() {
  if (pipe2(fds_, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  const int flags = fcntl(fds_[1], F_GETFL);
  fcntl(fds_[1], F_SETFL, flags | O_NONBLOCK);
  const std::string block(4096, 'x');
  while (write(fds_[1], block.data(), block.size()) > 0) {
  }
  fcntl(fds_[1], F_SETFL, flags);  // the child must see a blocking pipe, as a shell gives it
}

BlockedPipe::~BlockedPipe() {
  for (int fd : fds_) {
    if (fd >= 0) close(fd);
  }
}

void BlockedPipe::close_write_end() {
  if (fds_[1] >= 0) close(fds_[1]);
  fds_[1] = -1;
}

ProcessResult Background::stop(int sig, std::chrono::milliseconds timeout) {
  if (!done_) kill(pid_, sig);
  return wait(timeout);
}

namespace {

// Binds a UDP socket to 127.0.0.1:port (0: any free port); the port bound, or -1.
int bind_probe(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  int bound = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    socklen_t len = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    bound = ntohs(a.sin_port);
  }
  close(fd);
  return bound;
}

}  // namespace

int free_udp_port() {
  // Below the kernel's ephemeral range (net.ipv4.ip_local_port_range, 32768-60999 by
  // default): a port handed out for bind(0) may be taken, between this check and
  // curtain's own bind, by any socket bound to port 0 in a test running alongside (a
  // liblo client, curtain's sending socket), and a curtain that cannot bind its port
  // carries on without it, so the test's datagrams would vanish. No socket bound to port
  // 0 gets one of these. Each process walks its own sequence, from its pid.
  static std::atomic<int> next{0};
  constexpr int kFirst = 20000, kCount = 12000;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const int port = kFirst + (static_cast<int>(getpid()) * 131 + next.fetch_add(1) * 97) % kCount;
    if (bind_probe(port) == port) return port;
  }
  return bind_probe(0);
}

namespace {

// The pid holding socket inode `inode`, or "?" (a process of another user, or gone).
std::string socket_owner(const std::string& inode) {
  const std::string wanted = "socket:[" + inode + "]";
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return "?";
  std::string owner = "?";
  for (dirent* e = readdir(proc); e != nullptr && owner == "?"; e = readdir(proc)) {
    if (e->d_name[0] < '1' || e->d_name[0] > '9') continue;
    const std::string fd_dir = std::string("/proc/") + e->d_name + "/fd";
    DIR* fds = opendir(fd_dir.c_str());
    if (fds == nullptr) continue;
    while (dirent* f = readdir(fds)) {
      char target[64] = {};
      const std::string link = fd_dir + "/" + f->d_name;
      const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
      if (n > 0 && wanted == std::string(target, static_cast<std::size_t>(n))) owner = e->d_name;
    }
    closedir(fds);
  }
  closedir(proc);
  if (owner == "?") return owner;
  std::string comm = read_file("/proc/" + owner + "/comm");
  if (!comm.empty() && comm.back() == '\n') comm.pop_back();
  return owner + " (" + comm + ")";
}

}  // namespace

std::string udp_port_report(const std::vector<int>& ports) {
  std::ostringstream out;
  std::vector<bool> seen(ports.size(), false);
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::istringstream lines(read_file(table));
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line)) {
      // sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops
      std::istringstream f(line);
      std::string sl, local, remote, st, queues, timer, retransmits, uid, timeout, inode, ref, pointer, drops;
      f >> sl >> local >> remote >> st >> queues >> timer >> retransmits >> uid >> timeout >> inode >> ref >> pointer >>
          drops;
      const std::size_t colon = local.rfind(':');
      if (colon == std::string::npos || queues.find(':') == std::string::npos) continue;
      const int port = std::stoi(local.substr(colon + 1), nullptr, 16);
      for (std::size_t i = 0; i < ports.size(); ++i) {
        if (ports[i] != port) continue;
        seen[i] = true;
        out << "udp port " << port << " (" << table << " " << local << " -> " << remote << "): rx_queue "
            << std::stoul(queues.substr(queues.find(':') + 1), nullptr, 16) << " bytes, drops " << drops
            << ", held by pid " << socket_owner(inode) << "\n";
      }
    }
  }
  for (std::size_t i = 0; i < ports.size(); ++i) {
    if (!seen[i]) out << "udp port " << ports[i] << ": no socket bound\n";
  }
  return out.str();
}

std::string unique_path(const std::string& dir, const std::string& name) {
  static std::atomic<int> next{0};
  return temp_dir(dir) + "/" + name + "-" + std::to_string(getpid()) + "-" + std::to_string(next.fetch_add(1));
}

std::string curtain_bin() {
  if (const char* bin = std::getenv("CURTAIN_TEST_BIN"); bin && *bin) return bin;
#ifdef CURTAIN_BIN
  return CURTAIN_BIN;
#else
  return "curtain";
#endif
}

double slowdown() {
  const char* text = std::getenv("CURTAIN_TEST_SLOWDOWN");
  if (!text || !*text) return 1.0;
  char* end = nullptr;
  const double factor = std::strtod(text, &end);
  return *end == '\0' && factor >= 1.0 && factor <= 100.0 ? factor : 1.0;
}

}  // namespace curtain::testing
