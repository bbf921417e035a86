#include "curtain/app/config_watch.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace curtain::app {

ConfigWatch::ConfigWatch(std::string config_path, std::string tuned_path) {
  config_.path = std::move(config_path);
  tuned_.path = std::move(tuned_path);
  look(config_);
  look(tuned_);
}

void ConfigWatch::look(Seen& file) {
  file.signature.clear();
  file.problem.clear();
  if (file.path.empty()) return;
  struct stat st {};
  if (::stat(file.path.c_str(), &st) != 0) {
    file.problem = errno == ENOENT ? "it is gone" : std::string("it cannot be read: ") + std::strerror(errno);
    return;
  }
  file.signature = std::to_string(st.st_ino) + ":" + std::to_string(st.st_size) + ":" +
                   std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) + ":" +
                   std::to_string(st.st_mode);
  // Only a regular file is read: a FIFO put in its place would block the frame loop.
  if (!S_ISREG(st.st_mode)) {
    file.problem = "it is no longer a regular file";
  } else if (::access(file.path.c_str(), R_OK) != 0) {
    file.problem = std::string("it cannot be read: ") + std::strerror(errno);
  }
}

ConfigWatch::Check ConfigWatch::check() {
  Check out;
  const Seen config_before = config_, tuned_before = tuned_;
  look(config_);
  look(tuned_);
  if (config_.path.empty()) return out;
  if (!config_.problem.empty()) {
    // Told once: a file that stays gone or unreadable for a week is one line.
    if (config_.problem != config_before.problem) {
      out.warnings.push_back("config " + config_.path + ": " + config_.problem +
                             "; the run keeps the config it has, and reads the file again when it is back");
    }
    tuned_ = tuned_before;  // a change to the tuned file is seen once the config is back
    return out;
  }
  if (!config_before.problem.empty()) out.notes.push_back("config " + config_.path + " is back");
  const bool tuned_changed = tuned_.signature != tuned_before.signature || tuned_.problem != tuned_before.problem;
  out.reload = config_.signature != config_before.signature || tuned_changed;
  return out;
}

void ConfigWatch::written(const std::string& path) {
  if (path == config_.path) look(config_);
  if (path == tuned_.path) look(tuned_);
}

void ConfigWatch::set_tuned_path(const std::string& path) {
  if (path == tuned_.path) return;
  tuned_.path = path;
  look(tuned_);
}

}  // namespace curtain::app
