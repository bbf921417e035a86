// What `curtain run` watches for a hot reload: the config file and the tuned file it names
// (config.tuned_path). A change to either (its time, size, inode or mode) asks for a
// reload. A config file that disappears or cannot be read any more (removed, replaced by a
// directory or a FIFO, its read permission taken away) is told once, and the run keeps
// the config it has; when the file comes back it is reloaded and that is told too.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace curtain::app {

class ConfigWatch {
 public:
  ConfigWatch(std::string config_path, std::string tuned_path);

  struct Check {
    bool reload = false;
    std::vector<std::string> warnings;  // each told once, until the file is back
    std::vector<std::string> notes;     // the file is back
  };
  // Compares both files with what was seen last. Cheap: two stat() and an access() call.
  Check check();
  // A file curtain itself wrote (`s`): its new state is not an edit.
  void written(const std::string& path);
  // After a reload that named another tuned file.
  void set_tuned_path(const std::string& path);
  const std::string& config_path() const { return config_.path; }

 private:
  struct Seen {
    std::string path;
    std::string signature;  // "" when missing
    std::string problem;    // why it cannot be read, "" when it can
  };
  static void look(Seen& file);

  Seen config_;
  Seen tuned_;
};

}  // namespace curtain::app
