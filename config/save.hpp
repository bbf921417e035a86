// Writing settings back into a config file without losing what a technician wrote in it:
// values are replaced in place, comments and layout stay, missing keys are added to their
// section (or a new section at the end).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/config.hpp"

namespace curtain::config {

// `changes`: dotted key and its new value as TOML text.
std::string update_toml_text(std::string_view text, const std::vector<std::pair<std::string, std::string>>& changes);

// The keys whose values differ between `from` and `to`, with `to`'s values as TOML text.
std::vector<std::pair<std::string, std::string>> changed_keys(const Config& from, const Config& to);

struct SaveResult {
  bool ok = false;
  std::string path;   // where it was written (a copy if the file was read-only)
  std::string error;
  std::size_t changed = 0;
};

// Writes `current` into `path`, editing only the keys that differ from what the file
// holds now. A read-only (or missing-directory) file is left alone and the result goes
// to `path` + ".saved.toml" instead.
SaveResult save_config(const std::string& path, const Config& current);

}  // namespace curtain::config
