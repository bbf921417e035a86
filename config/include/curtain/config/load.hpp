// Reading the config: a TOML file on top of the defaults, then --set overrides, then the
// rules that involve several keys. Every problem is reported with where it came from
// (file:line:col, or "--set"), and nothing is applied unless all of it is valid.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "curtain/config/config.hpp"
#include "curtain/render/image_file.hpp"

namespace curtain::config {

struct Diagnostic {
  std::string source;  // file path, or "--set"
  int line = 0;        // 1-based; 0 when unknown
  int column = 0;
  std::string message;
  // "F:LINE:COL: message" (or "source: message" without a position).
  std::string str() const;
};

// How far the checks read the files render.texture and render.backdrop name.
enum class ImageCheck {
  // The header: a readable regular file, a PNG or JPEG, within render.max_image_pixels and
  // its memory. A few reads: for every /curtain/set, panel edit and reload, which must not
  // stall the frame loop (the window reads a changed image on its loader thread).
  header,
  // Every byte, and decoded: check-config and the start, where a truncated or corrupt
  // image is refused at the line that named it.
  decode,
};

struct LoadResult {
  Config config;
  std::vector<Diagnostic> errors;
  // With ImageCheck::decode, the images the check decoded, for the window to show rather
  // than read the files a second time.
  std::vector<render::DecodedImage> images;
  // config.tuned_path as the file or --set named it ("" for none), and why that file was
  // left out when it was (it exists but cannot be read, or a value in it is invalid): the
  // config is then loaded without it. A tuned file that does not exist yet is no error.
  std::string tuned_path;
  std::vector<Diagnostic> tuned_errors;
  // Where each key that is not at its default was set: "F:LINE" or "--set".
  std::map<std::string, std::string> set_at;
  bool ok() const { return errors.empty(); }
};

// Defaults, then `path` (skipped when empty), then the tuned file it names
// (config.tuned_path, when that file exists), then `assignments` ("key=value", the value
// read as TOML, or as a string when it is not valid TOML).
LoadResult load(const std::string& path, const std::vector<std::string>& assignments,
                ImageCheck images = ImageCheck::decode);

// Applies TOML text on top of `config`, reporting problems against `source`.
void apply_toml(std::string_view text, const std::string& source, Config& config, std::vector<Diagnostic>& errors);
// Applies one "key=value" override.
void apply_assignment(std::string_view assignment, Config& config, std::vector<Diagnostic>& errors);
// Rules between keys (e.g. tear.distance must exceed cloth.spacing), and the image files'
// headers (a setting changes one key: no image is decoded for it).
void validate(const Config& config, std::vector<Diagnostic>& errors, ImageCheck images = ImageCheck::header);

// "" when `text` is within the limits toml++ is given text under (size, dotted key parts,
// nesting: toml++ recurses, so deeper text would overflow the stack), else "LINE:COL: why".
std::string toml_limits_problem(std::string_view text);

// A complete, commented default config file: every key with its description, type,
// unit and range. Loading it gives the defaults.
std::string print_defaults();
// A Markdown table of every key (docs/config.md).
std::string print_markdown_table();
// Every key with the value `loaded` ended with, as TOML, each with where it was set
// (`curtain config --print-effective`).
std::string print_effective(const LoadResult& loaded, const std::string& path);

}  // namespace curtain::config
