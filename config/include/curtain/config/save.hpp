// Writing settings back into a config file without losing what a technician wrote in it:
// a value is replaced where it is written, a missing key is added where its table's keys
// are written (or in a new table at the end), and comments and layout stay. The text is
// read with toml++ (where each value starts and ends), and what would be written is
// parsed again and compared before anything is written: the file is valid TOML that
// holds the new values and every other value as it was, or it is left alone.
// README, Keys (the `s` key), and docs/calibration.md say the same for users.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "curtain/config/config.hpp"

namespace curtain::config {

// Dotted key (each part a bare key, or any text, which is then quoted) and its new value
// as TOML text.
using KeyChanges = std::vector<std::pair<std::string, std::string>>;

struct TextUpdate {
  bool ok = false;
  std::string text;   // the new text, when ok
  std::string error;  // why the text cannot take the changes, when not
};

// `text` with `changes` written in, or a refusal: when `text` is not valid TOML, when a
// key's place holds a table or an array of tables, or when the result would not parse
// back to exactly the old values with the changed ones replaced.
TextUpdate update_toml_text(std::string_view text, const KeyChanges& changes);

// The keys whose values differ between `from` and `to`, with `to`'s values as TOML text.
KeyChanges changed_keys(const Config& from, const Config& to);

struct SaveResult {
  bool ok = false;
  std::string path;  // where it was written (a copy if the file was read-only)
  std::string error;
  std::size_t changed = 0;
};

// Writes into `path` the keys whose values differ between `started` (what the run loaded:
// the file and its --set overrides) and `current` (after the window, the panel and OSC
// changed it), and nothing else: a --set given for one run never ends up in the file.
// Comments, layout and the file's mode stay. A file that is read-only (no owner write
// bit, even for root) or cannot be written is left alone, and the result goes to
// `path` + ".saved.toml" instead.
SaveResult save_config(const std::string& path, const Config& started, const Config& current);

// Writes `changes` into `path` the same way: update_toml_text, then util::write_file
// (a temporary beside the file renamed over it; a symbolic link's target gets the change),
// a missing file created; a read-only one left alone for `path` + ".saved.toml". A text
// update that is refused writes nothing anywhere and says why. For keys outside the
// schema too ([custom.<name>] tables).
SaveResult save_keys(const std::string& path, const KeyChanges& changes);

}  // namespace curtain::config
