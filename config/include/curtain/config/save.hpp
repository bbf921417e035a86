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

// Values to write, with a note, and keys to turn into comments (calibrate: the transform
// with when and how it was fitted, and the ranges it replaces kept, commented out).
struct TextEdits {
  KeyChanges set;
  // One comment line ("# " + note) written right above each key of `set`. A comment
  // line already there that starts with "# " + note_marker is replaced, so a key
  // written again keeps one note, not a stack of them. "" for none.
  std::string note;
  std::string note_marker;
  // Keys whose statements become comments ("# x_min = -1.0  # " + comment_out_note), so
  // their text stays in the file to restore by hand. A key not in the file is nothing to
  // do; one inside an inline table, where no comment can go, is left as it is (listed
  // in TextUpdate::left).
  std::vector<std::string> comment_out;
  std::string comment_out_note;
};

struct TextUpdate {
  bool ok = false;
  std::string text;                        // the new text, when ok
  std::string error;                       // why the text cannot take the changes, when not
  std::vector<std::string> commented_out;  // keys of TextEdits::comment_out now comments
  std::vector<std::string> left;           // and those in the text that could not be (an inline table)
};

// `text` with `changes` written in, or a refusal: when `text` is not valid TOML, when a
// key's place holds a table or an array of tables, or when the result would not parse
// back to exactly the old values with the changed ones replaced.
TextUpdate update_toml_text(std::string_view text, const KeyChanges& changes);
// The same with notes and keys commented out: the result must parse back to the old
// values with the set ones replaced and the commented-out ones gone, and nothing else.
TextUpdate edit_toml_text(std::string_view text, const TextEdits& edits);

// The keys whose values differ between `from` and `to`, with `to`'s values as TOML text.
KeyChanges changed_keys(const Config& from, const Config& to);

struct SaveResult {
  bool ok = false;
  std::string path;  // where it was written (a copy if the file was read-only)
  std::string error;
  std::size_t changed = 0;
  std::vector<std::string> commented_out;  // keys of TextEdits::comment_out now comments
  std::vector<std::string> left;           // and those that could not be (TextUpdate::left)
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
// The same with notes and keys commented out (edit_toml_text).
SaveResult save_edits(const std::string& path, const TextEdits& edits);

}  // namespace curtain::config
