// The files one command reads and writes, checked before it writes anything: a file it
// writes must not be another of them (`--record x.pcap --state-out x.pcap` would replace
// the recording with the state file, `--state-out` on the --config would destroy it),
// however the two are spelt: the same device and inode, or the same place once links
// and ".." are resolved (util::same_file). A character device such as /dev/null is no
// clash. docs/architecture.md, Writing files.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace curtain::app {

struct CommandFile {
  CommandFile(std::string option_name, std::string file, bool is_written = false, std::vector<std::string> moved = {})
      : option(std::move(option_name)), path(std::move(file)), written(is_written), moved_to(std::move(moved)) {}

  std::string option;  // as the user gave it: "--record", "--config", "the capture file"
  std::string path;    // "" when not given
  bool written = false;
  // Also written: where earlier files of this one are moved (--record's rotation).
  std::vector<std::string> moved_to;
};

// "" when no written file is also another of `files`; else "--a and --b name the same
// file (path): ..." for the first such pair (bad usage: exit 2).
std::string clashing_files(const std::vector<CommandFile>& files);

// `--record F` with the names record.keep moves its earlier recordings to.
CommandFile recording_file(const std::string& path, int keep);

}  // namespace curtain::app
