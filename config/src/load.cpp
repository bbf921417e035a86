#include "curtain/config/load.hpp"

#include "curtain/util/printable.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <toml++/toml.h>

#include "curtain/config/schema.hpp"
#include "curtain/render/image_file.hpp"
#include "curtain/render/warp.hpp"
#include "curtain/sim/cloth.hpp"

namespace curtain::config {

namespace {

// Where each key was last set, so rules between keys can point at a line.
using Origins = std::map<std::string, Diagnostic, std::less<>>;

// Limits checked before toml++ sees the text. toml++ parses dotted keys by recursion, so
// a table header or key with ~35,000 dotted parts overflows an 8 MiB stack (a crash, not
// an error); the limits refuse such text with a position instead. They are far above any
// real config: the deepest key in the schema has 3 parts (mapping.tuio.x_min), a config
// is a few kB, and no value nests arrays or inline tables more than 1 deep.
constexpr std::size_t kMaxBytes = 1 << 20;  // 1 MiB
constexpr int kMaxKeyParts = 16;
constexpr std::size_t kMaxNesting = 32;

std::string too_big(std::uintmax_t bytes, const char* what) {
  return std::string(what) + " is " + std::to_string(bytes) + " bytes; the limit is " + std::to_string(kMaxBytes);
}

struct ScanProblem {
  int line = 0;
  int column = 0;
  std::string message;
};

// A linear pre-scan of TOML text for the limits above. It knows just enough TOML to
// find keys and brackets: comments, the four kinds of strings (so a dot or bracket in a
// string is not counted), table headers, keys and values. It does not judge the syntax;
// toml++ does that afterwards. Every byte is looked at once, so it is O(text size).
class LimitScan {
 public:
  explicit LimitScan(std::string_view text) : t_(text) {}

  std::optional<ScanProblem> run() {
    std::vector<char> open;   // '[' or '{' of the values being read
    bool key_context = true;  // a key (or at the top level a [header]) comes next
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\n') {
        end_key();
        if (open.empty()) key_context = true;
        advance();
      } else if (c == ' ' || c == '\t' || c == '\r') {
        advance();
      } else if (c == '#') {
        while (i_ < t_.size() && t_[i_] != '\n') advance();
      } else if (key_context) {
        if (c == '=') {
          end_key();
          key_context = false;
          advance();
        } else if (c == '[' && open.empty() && !in_key_) {  // [table] or [[array of tables]]
          advance();
          if (i_ < t_.size() && t_[i_] == '[') advance();
        } else if (c == ']') {
          end_key();
          advance();
        } else if (c == '}' && !open.empty() && open.back() == '{') {  // {} or a trailing comma
          end_key();
          open.pop_back();
          key_context = false;
          advance();
        } else if (c == '.') {
          if (!in_key_) start_key();
          if (++parts_ > kMaxKeyParts) {
            return ScanProblem{key_line_, key_column_,
                               "a key with more than " + std::to_string(kMaxKeyParts) +
                                   " dotted parts; no curtain key has more than 3"};
          }
          advance();
        } else {
          if (!in_key_) start_key();
          if (c == '"' || c == '\'') {
            skip_string();
          } else {
            advance();
          }
        }
      } else if (c == '"' || c == '\'') {
        skip_string();
      } else if (c == '[' || c == '{') {
        open.push_back(c);
        if (open.size() > kMaxNesting) {
          return ScanProblem{line_, column_,
                             "arrays and inline tables nested more than " + std::to_string(kMaxNesting) + " deep"};
        }
        key_context = c == '{';
        advance();
      } else if (c == ']' || c == '}') {
        if (!open.empty() && open.back() == (c == ']' ? '[' : '{')) open.pop_back();
        advance();
      } else if (c == ',') {
        key_context = !open.empty() && open.back() == '{';
        advance();
      } else {
        advance();
      }
    }
    return std::nullopt;
  }

 private:
  void start_key() {
    in_key_ = true;
    parts_ = 1;
    key_line_ = line_;
    key_column_ = column_;
  }
  void end_key() { in_key_ = false; }

  // One byte on; columns count code points, as toml++'s do.
  void advance() {
    const bool newline = t_[i_] == '\n';
    ++i_;
    if (newline) {
      ++line_;
      column_ = 1;
    } else if (i_ < t_.size() && (static_cast<unsigned char>(t_[i_]) & 0xc0) != 0x80) {
      ++column_;
    }
  }

  // From an opening quote to just past the closing one (or the end of the line, for an
  // unterminated one-line string, which toml++ then reports).
  void skip_string() {
    const char q = t_[i_];
    const bool basic = q == '"';
    auto at_triple = [&] { return i_ + 2 < t_.size() && t_[i_] == q && t_[i_ + 1] == q && t_[i_ + 2] == q; };
    if (at_triple()) {
      for (int k = 0; k < 3; ++k) advance();
      while (i_ < t_.size()) {
        if (basic && t_[i_] == '\\') {
          advance();
          if (i_ < t_.size()) advance();
        } else if (at_triple()) {
          for (int k = 0; k < 3; ++k) advance();
          // """a"""" is the string a": up to two more quotes belong to it.
          for (int k = 0; k < 2 && i_ < t_.size() && t_[i_] == q; ++k) advance();
          return;
        } else {
          advance();
        }
      }
      return;
    }
    advance();
    while (i_ < t_.size() && t_[i_] != '\n') {
      if (basic && t_[i_] == '\\') {
        advance();
        if (i_ < t_.size() && t_[i_] != '\n') advance();
      } else if (t_[i_] == q) {
        advance();
        return;
      } else {
        advance();
      }
    }
  }

  std::string_view t_;
  std::size_t i_ = 0;
  int line_ = 1;
  int column_ = 1;
  bool in_key_ = false;
  int parts_ = 0;
  int key_line_ = 0;
  int key_column_ = 0;
};

// The size and depth limits, for text about to go to toml::parse.
std::optional<ScanProblem> check_limits(std::string_view text, const char* what) {
  if (text.size() > kMaxBytes) return ScanProblem{1, 1, too_big(text.size(), what)};
  return LimitScan(text).run();
}

Diagnostic at(const std::string& source, const toml::source_region& region, std::string message) {
  return Diagnostic{source, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column),
                    std::move(message)};
}

// One entry of a tuple_list: an array of integers, numbers and strings; nullopt when the
// node is anything else (its elements' kinds are checked against the key's fields later).
std::optional<Tuple> to_tuple(const toml::node& node) {
  const toml::array* arr = node.as_array();
  if (!arr) return std::nullopt;
  Tuple out;
  for (const toml::node& e : *arr) {
    if (auto i = e.as_integer()) {
      out.emplace_back(i->get());
    } else if (auto f = e.as_floating_point()) {
      out.emplace_back(f->get());
    } else if (auto str = e.as_string()) {
      out.emplace_back(str->get());
    } else {
      return std::nullopt;
    }
  }
  return out;
}

// The TOML node as a Value of the key's kind; nullopt when the TOML type cannot be one.
std::optional<Value> to_value(const toml::node& node, const Key& key) {
  if (auto v = node.as_boolean()) return Value{v->get()};
  if (auto v = node.as_integer()) return Value{v->get()};
  if (auto v = node.as_floating_point()) return Value{v->get()};
  if (auto v = node.as_string()) return Value{v->get()};
  if (auto arr = node.as_array()) {
    if (key.kind == Kind::string_list) {
      std::vector<std::string> out;
      for (const toml::node& e : *arr) {
        auto s = e.as_string();
        if (!s) return std::nullopt;
        out.push_back(s->get());
      }
      return Value{out};
    }
    if (key.kind == Kind::number_list) {
      std::vector<double> out;
      for (const toml::node& e : *arr) {
        if (auto i = e.as_integer()) {
          out.push_back(static_cast<double>(i->get()));
        } else if (auto f = e.as_floating_point()) {
          out.push_back(f->get());
        } else {
          return std::nullopt;
        }
      }
      return Value{out};
    }
    if (key.kind == Kind::integer_list) {
      std::vector<std::int64_t> out;
      for (const toml::node& e : *arr) {
        auto i = e.as_integer();
        if (!i) return std::nullopt;
        out.push_back(i->get());
      }
      return Value{out};
    }
    if (key.kind == Kind::tuple_list) {
      std::vector<Tuple> out;
      for (const toml::node& e : *arr) {
        std::optional<Tuple> entry = to_tuple(e);
        if (!entry) return std::nullopt;
        out.push_back(std::move(*entry));
      }
      return Value{out};
    }
  }
  return std::nullopt;
}

// Errors reported one by one; past this many they are summed up in one last line
// (cap_errors), and no suggestion is searched for: 80,000 short unknown keys in a 1 MiB
// file took 22 s of did-you-mean and printed 80,000 lines.
constexpr std::size_t kMaxErrors = 20;

std::string did_you_mean(const std::string& name, const std::vector<Diagnostic>& errors) {
  if (errors.size() >= kMaxErrors) return "";
  const std::string s = suggest_key(name);
  return s.empty() ? std::string{} : "; did you mean '" + s + "'?";
}

std::string unknown_key_message(const std::string& name, const std::vector<Diagnostic>& errors) {
  return "unknown key " + echo(name) + did_you_mean(name, errors);
}

// Keeps the first kMaxErrors errors from `from` on and replaces the rest with one line
// at the first one left out, so the summary has a location too.
void cap_errors(std::vector<Diagnostic>& errors, std::size_t from) {
  if (errors.size() - from <= kMaxErrors) return;
  Diagnostic more = errors[from + kMaxErrors];
  more.message = std::to_string(errors.size() - from - kMaxErrors) + " more errors from here on, not shown";
  errors.resize(from + kMaxErrors);
  errors.push_back(std::move(more));
}

// The keys that name an image file (render/include/curtain/render/image_file.hpp reads them).
bool is_image_key(std::string_view name) { return name == "render.texture" || name == "render.backdrop"; }

// Whether a [custom.<name>] table named `name` would be one mapping past the most a
// config holds (a table already there can always be edited).
bool one_custom_mapping_too_many(std::string_view name, const Config& config) {
  const auto& mappings = config.input.custom;
  return mappings.size() >= input::InputDef::kMaxCustom &&
         std::none_of(mappings.begin(), mappings.end(), [&](const auto& c) { return c.name == name; });
}

std::string too_many_custom_mappings() {
  return "at most " + std::to_string(input::InputDef::kMaxCustom) + " [custom.<name>] mappings";
}

// A key of the schema, or of a [custom.<name>] table, whose keys are built into `custom`
// (they are named by the config, so they are not in the schema).
const Key* find_config_key(std::string_view name, std::vector<Key>& custom) {
  if (const Key* key = find_key(name)) return key;
  if (const std::optional<std::size_t> index = output_index(name)) {
    if (*index >= render::RenderDef::kMaxOutputs) return nullptr;
    custom = output_keys(*index);
    for (const Key& key : custom) {
      if (key.name == name) return &key;
    }
    return nullptr;
  }
  const std::optional<std::string_view> mapping = custom_mapping_name(name);
  if (!mapping) return nullptr;
  custom = custom_mapping_keys(std::string(*mapping));
  for (const Key& key : custom) {
    if (key.name == name) return &key;
  }
  return nullptr;
}

// A table of the schema, "custom", or a [custom.<name>] table with a valid name.
bool is_config_section(std::string_view name) {
  if (is_section(name) || name == "custom") return true;
  return name.substr(0, 7) == "custom." && valid_custom_name(name.substr(7));
}

// Sets one key from a TOML node, or reports why not.
void set_from_node(const std::string& name, const toml::node& node, const std::string& source,
                   const toml::source_region& key_region, Config& config, std::vector<Diagnostic>& errors,
                   Origins* origins) {
  std::vector<Key> custom;
  const Key* key = find_config_key(name, custom);
  if (!key) {
    errors.push_back(at(source, key_region, unknown_key_message(name, errors)));
    return;
  }
  // A list of tuples is checked entry by entry first, so an error points at its entry.
  if (const toml::array* entries = node.as_array(); entries && key->kind == Kind::tuple_list) {
    for (std::size_t i = 0; i < entries->size(); ++i) {
      const toml::node& entry = *entries->get(i);
      std::optional<Tuple> tuple = to_tuple(entry);
      const std::string problem = tuple ? validate_tuple(*key, *tuple) : "expected an array such as [15, 3]";
      if (!problem.empty()) {
        errors.push_back(at(source, entry.source(), name + ": entry " + std::to_string(i + 1) + ": " + problem));
        return;
      }
    }
  }
  std::optional<Value> value = to_value(node, *key);
  std::string problem;
  if (!value) {
    problem = "expected " + describe(*key);
  } else {
    problem = validate_value(*key, *value);
  }
  if (!problem.empty()) {
    errors.push_back(at(source, node.source(), name + ": " + problem));
    return;
  }
  // An image or the tuned file named in a file is found next to it, wherever curtain was started from.
  if (is_image_key(name) || name == "config.tuned_path") {
    const std::filesystem::path image(std::get<std::string>(*value));
    if (!image.empty() && image.is_relative()) {
      const std::filesystem::path dir = std::filesystem::path(source).parent_path();
      if (!dir.empty()) value = Value{(dir / image).lexically_normal().string()};
    }
  }
  key->set(config, *value);
  if (origins) (*origins)[name] = at(source, node.source(), "");
}

void walk(const toml::table& table, const std::string& prefix, const std::string& source, Config& config,
          std::vector<Diagnostic>& errors, Origins* origins);

constexpr const char* kOutputTables = "render.output";

// [[render.output]]: the file's tables are the whole list of outputs, each walked under
// "render.output.<index>" (its position, from 0). An empty table is an output with every
// default, so the list is sized first.
void walk_outputs(const toml::node& node, const std::string& source, const toml::source_region& key_region,
                  Config& config, std::vector<Diagnostic>& errors, Origins* origins) {
  const toml::array* tables = node.as_array();
  const bool all_tables = tables != nullptr &&
                          std::all_of(tables->begin(), tables->end(), [](const toml::node& e) { return e.is_table(); });
  if (!all_tables) {
    errors.push_back(at(source, key_region,
                        std::string(kOutputTables) + " is an array of tables: give each output as a [[" +
                            kOutputTables + "]] table with its keys"));
    return;
  }
  if (tables->size() > render::RenderDef::kMaxOutputs) {
    errors.push_back(
        at(source, tables->get(render::RenderDef::kMaxOutputs)->source(),
           "at most " + std::to_string(render::RenderDef::kMaxOutputs) + " [[" + kOutputTables + "]] tables"));
    return;
  }
  config.render.outputs.assign(tables->size(), render::OutputDef{});
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const std::string prefix = std::string(kOutputTables) + "." + std::to_string(i);
    if (origins) (*origins)[prefix] = at(source, tables->get(i)->source(), "");
    walk(*tables->get(i)->as_table(), prefix, source, config, errors, origins);
  }
}

void walk(const toml::table& table, const std::string& prefix, const std::string& source, Config& config,
          std::vector<Diagnostic>& errors, Origins* origins) {
  for (auto&& [k, node] : table) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const toml::source_region& key_region = k.source();
    if (name == kOutputTables) {
      if (node.is_table()) {
        errors.push_back(at(source, key_region,
                            "[" + name + "] is one table; outputs are an array of tables: write [[" + name + "]]"));
      } else {
        walk_outputs(node, source, key_region, config, errors, origins);
      }
      continue;
    }
    std::vector<Key> custom;
    if (const toml::table* sub = node.as_table()) {
      if (find_config_key(name, custom)) {
        errors.push_back(at(source, key_region, name + ": expected a value, not a table"));
      } else if (is_config_section(name)) {
        const std::string_view leaf = k.str();  // (clang 14 cannot capture a structured binding)
        if (prefix == "custom" && one_custom_mapping_too_many(leaf, config)) {
          errors.push_back(at(source, key_region, too_many_custom_mappings()));
          continue;
        }
        walk(*sub, name, source, config, errors, origins);
      } else if (prefix == "custom") {
        errors.push_back(at(source, key_region,
                            "a custom mapping's name is 1 to 32 letters, digits, '_' and '-', not " + echo(k.str())));
      } else {
        errors.push_back(at(source, key_region, "unknown table " + echo(name, '[', ']') + did_you_mean(name, errors)));
      }
      continue;
    }
    if (!find_config_key(name, custom) && is_config_section(name)) {
      errors.push_back(at(source, key_region, "'" + name + "' is a table; give its keys, e.g. [" + name + "]"));
      continue;
    }
    set_from_node(name, node, source, key_region, config, errors, origins);
  }
}

void apply_toml_impl(std::string_view text, const std::string& source, Config& config, std::vector<Diagnostic>& errors,
                     Origins* origins) {
  if (auto problem = check_limits(text, "the config")) {
    errors.push_back(Diagnostic{source, problem->line, problem->column, std::move(problem->message)});
    return;
  }
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    errors.push_back(at(source, e.source(), std::string(e.description())));
    return;
  }
  walk(table, "", source, config, errors, origins);
}

void apply_assignment_impl(std::string_view assignment, Config& config, std::vector<Diagnostic>& errors,
                           Origins* origins) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    errors.push_back(Diagnostic{"--set", 0, 0, "expected key=value, got " + echo(assignment)});
    return;
  }
  std::string name(assignment.substr(0, eq));
  while (!name.empty() && name.back() == ' ') name.pop_back();
  const std::string text(assignment.substr(eq + 1));
  std::vector<Key> custom;
  const Key* key = find_config_key(name, custom);
  if (!key) {
    errors.push_back(Diagnostic{"--set", 0, 0, unknown_key_message(name, errors)});
    return;
  }
  // An output's key names one that exists, or the next one (which it adds).
  if (const std::optional<std::size_t> index = output_index(name); index && *index > config.render.outputs.size()) {
    errors.push_back(Diagnostic{
        "--set", 0, 0,
        name + ": there " +
            (config.render.outputs.size() == 1 ? "is 1 output"
                                               : "are " + std::to_string(config.render.outputs.size()) + " outputs") +
            "; the next one is render.output." + std::to_string(config.render.outputs.size())});
    return;
  }
  // A key of a mapping not there yet adds it, as a [custom.<name>] table in a file would.
  if (const auto mapping = custom_mapping_name(name); mapping && one_custom_mapping_too_many(*mapping, config)) {
    errors.push_back(Diagnostic{"--set", 0, 0, name + ": " + too_many_custom_mappings()});
    return;
  }
  // The value is TOML when it parses as TOML, else a plain string (so cloth.pin=top works).
  // It goes through the same limits as a file first.
  const std::string toml_text = "v = " + text;
  if (text.size() > kMaxBytes) {
    errors.push_back(Diagnostic{"--set", 0, 0, name + ": " + too_big(text.size(), "the value")});
    return;
  }
  if (auto problem = LimitScan(toml_text).run()) {
    errors.push_back(Diagnostic{"--set", 0, 0, name + ": the value has " + problem->message});
    return;
  }
  std::optional<Value> value;
  try {
    const toml::table t = toml::parse(toml_text);
    if (const toml::node* node = t.get("v")) value = to_value(*node, *key);
    if (!value) {
      errors.push_back(Diagnostic{"--set", 0, 0,
                                  name + ": expected " + describe(*key) + ", got " +
                                      (text.size() <= kEchoLimit ? util::printable(text) : echo(text))});
      return;
    }
  } catch (const toml::parse_error&) {
    value = Value{text};
  }
  if (const std::string problem = validate_value(*key, *value); !problem.empty()) {
    errors.push_back(Diagnostic{"--set", 0, 0, name + ": " + problem});
    return;
  }
  key->set(config, *value);
  if (origins) (*origins)[name] = Diagnostic{"--set", 0, 0, ""};
}

// Every [[render.output]]'s warp (render/include/curtain/render/warp.hpp), and no two
// outputs on one part of one display. A problem is reported at the key at fault, else at
// the table's [[render.output]] line.
template <class Fail>
void validate_outputs(const Config& c, Fail& fail) {
  const auto& outputs = c.render.outputs;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string p = "render.output." + std::to_string(i);
    std::string leaf;
    const std::string problem = render::warp_problem(outputs[i], c.sim.world.width, c.sim.world.height, leaf);
    if (!problem.empty()) fail({p + "." + leaf, p}, problem);
  }
  int other = -1;
  const int i = render::overlapping_output(outputs, other);
  if (i >= 0) {
    const std::string p = "render.output." + std::to_string(i), q = "render.output." + std::to_string(other);
    fail({p + ".display_rect", p + ".display", p},
         "overlaps " + q + " on the same display: give each output on one display its own display_rect");
  }
}

void validate_impl(const Config& c, std::vector<Diagnostic>& errors, const Origins* origins, ImageCheck image_check,
                   std::vector<render::DecodedImage>* decoded) {
  // A rule between keys fails at the first of `keys` that the file or --set gave (the
  // one the message is about first, then the others it names), so every error has a
  // place. A failing rule always has one: the defaults pass every rule. The message
  // starts with keys[0]; when that key was not given, it says what it is.
  auto fail = [&](std::initializer_list<std::string> keys, const std::string& message) {
    const std::string& first = *keys.begin();
    Diagnostic d{"config", 0, 0, first + ": " + message};
    if (origins) {
      for (const std::string& k : keys) {
        if (auto it = origins->find(k); it != origins->end()) {
          d.source = it->second.source;
          d.line = it->second.line;
          d.column = it->second.column;
          if (k != first) {
            std::vector<Key> custom;
            if (const Key* key = find_config_key(first, custom)) {
              d.message += " (" + first + " is " + format_value(key->get(c)) + ", its default)";
            }
          }
          break;
        }
      }
    }
    errors.push_back(std::move(d));
  };
  auto value = [&](const std::string& name) {
    std::vector<Key> custom;
    const Key* key = find_config_key(name, custom);
    return key ? format_value(key->get(c)) : std::string("?");
  };
  const auto& s = c.sim;
  if (s.tear.enabled && !(s.tear.distance > s.cloth.spacing)) {
    fail({"tear.distance", "cloth.spacing", "tear.enabled"},
         "must exceed cloth.spacing (" + value("cloth.spacing") + "), or every link tears at rest");
  }
  if (!(s.world.width > 2 * s.world.margin)) {
    fail({"world.margin", "world.width"},
         "leaves no room: world.width (" + value("world.width") + ") must exceed twice the margin");
  }
  if (!(s.world.height > 2 * s.world.margin)) {
    fail({"world.margin", "world.height"},
         "leaves no room: world.height (" + value("world.height") + ") must exceed twice the margin");
  }
  if (static_cast<double>(s.cloth.columns) * s.cloth.rows > 16.0 * 1024 * 1024) {
    fail({"cloth.columns", "cloth.rows"},
         "cloth.columns * cloth.rows (" + value("cloth.rows") + ") must not exceed 16,777,216 particles");
  }
  if (sim::pins_on_floor(s.cloth.pin)) {
    // The floor modes derive the rows from cloth.top, the floor line and cloth.spacing.
    const double rows = sim::floor_mode_rows(s.cloth, s.world);
    const std::string floor = format_value(Value{static_cast<double>(sim::floor_line(s.world))});
    if (!(rows >= sim::ClothDef::rows_range.min)) {
      fail({"cloth.top", "cloth.pin", "world.height", "world.margin", "cloth.spacing"},
           "must be at least one cloth.spacing (" + value("cloth.spacing") +
               ") above the floor line world.height - world.margin (" + floor + ") when cloth.pin is " +
               value("cloth.pin") + ": the rows run from cloth.top down to the floor");
    } else if (rows > sim::ClothDef::rows_range.max) {
      fail({"cloth.spacing", "cloth.pin", "cloth.top", "world.height", "world.margin"},
           "fits " + format_value(Value{rows}) + " rows between cloth.top (" + value("cloth.top") +
               ") and the floor line world.height - world.margin (" + floor + ") when cloth.pin is " +
               value("cloth.pin") + "; at most " + std::to_string(static_cast<int>(sim::ClothDef::rows_range.max)) +
               " rows: raise cloth.spacing or cloth.top");
    }
  }
  // The images are checked here, so check-config, the start, a setting and a reload refuse
  // a missing, unreadable, oversized or (when decoded) corrupt file at the line that named
  // it, before any window shows a curtain without it.
  const auto& r = c.render;
  if (r.style == "textured" && r.texture.empty()) {
    fail({"render.style", "render.texture"}, "\"textured\" needs an image: set render.texture to a PNG or JPEG file");
  }
  const render::ImageLimits limits = render::ImageLimits::of(r);
  for (const auto& [name, path] : {std::pair<std::string, const std::string&>{"render.texture", r.texture},
                                   std::pair<std::string, const std::string&>{"render.backdrop", r.backdrop}}) {
    if (path.empty()) continue;
    std::string problem;
    if (image_check == ImageCheck::header) {
      problem = render::image_header_problem(path, limits);
    } else if (render::DecodedImage image; render::load_image(path, limits, image, problem) && decoded != nullptr) {
      decoded->push_back(std::move(image));
    }
    if (!problem.empty()) fail({name}, problem);
  }
  // Every mapping, built-in or [custom.<name>], under its key prefix `p`.
  auto check_mapping = [&](const std::string& p, const input::MappingDef& m, bool custom) {
    if (m.x_min == m.x_max) fail({p + "x_max", p + "x_min"}, "must differ from x_min (" + value(p + "x_min") + ")");
    if (m.y_min == m.y_max) fail({p + "y_max", p + "y_min"}, "must differ from y_min (" + value(p + "y_min") + ")");
    if (m.gate != input::GateMode::none && !(m.gate_min_m < m.gate_max_m)) {
      fail({p + "gate_max_m", p + "gate_min_m", p + "gate"},
           "must exceed gate_min_m (" + value(p + "gate_min_m") + ") when the gate is on");
    }
    if (custom && m.gate == input::GateMode::torso_distance) {
      fail({p + "gate"}, "a custom mapping has no torso joint to measure from; use \"depth\" (with z_arg) or \"none\"");
    }
    if (custom && m.joints.empty()) return;  // every joint is a pointer, so any may tear
    for (const std::string& joint : m.tear_joints) {
      if (std::find(m.joints.begin(), m.joints.end(), joint) == m.joints.end()) {
        fail({p + "tear_joints", p + "joints"}, shown_value(Value{joint}) + " is not in " + p + "joints (" +
                                                    value(p + "joints") + "); a tear joint must also be listed there");
        break;
      }
    }
  };
  for (std::size_t i = 0; i < input::kOscDialects.size(); ++i) {
    check_mapping(std::string("mapping.") + input::dialect_name(input::kOscDialects[i]) + ".", c.input.mappings[i],
                  false);
  }
  for (const input::CustomMappingDef& custom : c.input.custom) {
    const std::string p = "custom." + custom.name + ".";
    if (custom.address.empty()) {
      // Reported at whichever of the table's keys was given.
      std::string given = p + "address";
      if (origins) {
        const auto it = origins->lower_bound(p);
        if (it != origins->end() && it->first.compare(0, p.size(), p) == 0) given = it->first;
      }
      fail({p + "address", given},
           "is required: the OSC address pattern of the messages that carry the points, e.g. \"/hands/{id}/{joint}\"");
    }
    if (custom.points > 1 && custom.stride == 0) {
      fail({p + "stride", p + "points"},
           "must be more than 0 when points (" + value(p + "points") + ") is more than 1");
    }
    if (custom.x_arg < 0 || custom.y_arg < 0)
      fail({p + "x_arg", p + "y_arg"}, "x_arg and y_arg must name arguments (0 or more)");
    if (custom.mapping.gate == input::GateMode::depth && custom.z_arg < 0) {
      fail({p + "gate", p + "z_arg"}, "\"depth\" needs the depth: set z_arg");
    }
    check_mapping(p, custom.mapping, true);
  }
  validate_outputs(c, fail);
}

// The last line of defence for one-line messages: whatever a message echoes, it
// reaches a log or terminal with no raw control characters.
void make_printable(std::vector<Diagnostic>& errors, std::size_t from) {
  for (std::size_t i = from; i < errors.size(); ++i) {
    errors[i].source = util::printable(errors[i].source);
    errors[i].message = util::printable(errors[i].message);
  }
}

std::string section_of(const std::string& name) { return name.substr(0, name.rfind('.')); }
std::string leaf_of(const std::string& name) { return name.substr(name.rfind('.') + 1); }

// The text of a config or tuned file, checked for its size before it is read; nullopt
// (with the reason in `errors`) when it cannot be read. A regular file is checked by its
// size, anything else (a pipe, /dev/zero) by reading at most one byte more than the limit.
std::optional<std::string> read_config_text(const std::string& path, const char* what,
                                            std::vector<Diagnostic>& errors) {
  std::error_code ec;
  const bool directory = std::filesystem::is_directory(path, ec);
  std::ifstream in;
  if (!directory) in.open(path, std::ios::binary);
  if (!in.is_open() || !in) {
    errors.push_back(Diagnostic{path, 0, 0, std::string("cannot read ") + what});
    return std::nullopt;
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxBytes) {
    errors.push_back(Diagnostic{path, 1, 1, too_big(size, what)});
    return std::nullopt;
  }
  std::string text(kMaxBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxBytes) {
    errors.push_back(
        Diagnostic{path, 1, 1, std::string(what) + " is more than " + std::to_string(kMaxBytes) + " bytes, the limit"});
    return std::nullopt;
  }
  return text;
}

// What a load puts together, in order: the defaults, the config file, the tuned file,
// the --set overrides.
struct Layers {
  std::string path;
  const std::string* text = nullptr;  // the config file's, or none
  std::string tuned_path;
  std::optional<std::string> tuned_text;
  const std::vector<std::string>* assignments = nullptr;
};

void load_layers(const Layers& layers, ImageCheck images, LoadResult& result) {
  Origins origins;
  if (layers.text) apply_toml_impl(*layers.text, layers.path, result.config, result.errors, &origins);
  if (layers.tuned_text) {
    const std::string named = result.config.config.tuned_path;
    apply_toml_impl(*layers.tuned_text, layers.tuned_path, result.config, result.errors, &origins);
    if (const auto it = origins.find("config.tuned_path");
        it != origins.end() && it->second.source == layers.tuned_path) {
      result.errors.push_back(Diagnostic{it->second.source, it->second.line, it->second.column,
                                         "config.tuned_path is set in the config file or by --set, not in the tuned "
                                         "file"});
      result.config.config.tuned_path = named;
    }
  }
  for (const std::string& a : *layers.assignments) apply_assignment_impl(a, result.config, result.errors, &origins);
  if (result.errors.empty()) validate_impl(result.config, result.errors, &origins, images, &result.images);
  cap_errors(result.errors, 0);
  make_printable(result.errors, 0);
  for (const auto& [key, where] : origins) {
    result.set_at[key] =
        where.line > 0 ? util::printable(where.source) + ":" + std::to_string(where.line) : where.source;
  }
}

}  // namespace

std::string toml_limits_problem(std::string_view text) {
  const std::optional<ScanProblem> problem = check_limits(text, "the text");
  if (!problem) return "";
  return std::to_string(problem->line) + ":" + std::to_string(problem->column) + ": " + problem->message;
}

std::string Diagnostic::str() const {
  // Messages are made printable where they are made; this is the safety net for any
  // Diagnostic built elsewhere.
  const std::string s = util::printable(source), m = util::printable(message);
  if (line > 0) return s + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + m;
  return s + ": " + m;
}

void apply_toml(std::string_view text, const std::string& source, Config& config, std::vector<Diagnostic>& errors) {
  const std::size_t from = errors.size();
  apply_toml_impl(text, source, config, errors, nullptr);
  cap_errors(errors, from);
  make_printable(errors, from);
}

void apply_assignment(std::string_view assignment, Config& config, std::vector<Diagnostic>& errors) {
  const std::size_t from = errors.size();
  apply_assignment_impl(assignment, config, errors, nullptr);
  make_printable(errors, from);
}

void validate(const Config& config, std::vector<Diagnostic>& errors, ImageCheck images) {
  const std::size_t from = errors.size();
  validate_impl(config, errors, nullptr, images, nullptr);
  make_printable(errors, from);
}

LoadResult load(const std::string& path, const std::vector<std::string>& assignments, ImageCheck images) {
  LoadResult result;
  std::optional<std::string> text;
  if (!path.empty() && !(text = read_config_text(path, "the config file", result.errors))) {
    make_printable(result.errors, 0);
    return result;
  }
  // The tuned file is named by the config file or a --set: found before it is read.
  Config named;
  std::vector<Diagnostic> ignored;
  if (text) apply_toml_impl(*text, path, named, ignored, nullptr);
  for (const std::string& a : assignments) apply_assignment_impl(a, named, ignored, nullptr);
  Layers layers{path, text ? &*text : nullptr, named.config.tuned_path, std::nullopt, &assignments};
  std::error_code ec;
  if (!layers.tuned_path.empty() && (std::filesystem::exists(layers.tuned_path, ec) || ec)) {
    std::vector<Diagnostic> tuned_errors;
    layers.tuned_text = read_config_text(layers.tuned_path, "the tuned file", tuned_errors);
    result.tuned_errors = std::move(tuned_errors);
  }
  result.tuned_path = layers.tuned_path;
  load_layers(layers, images, result);
  // A tuned file that does not load is left out, and the config loads without it: the
  // administrator's file and the command line decide alone.
  const auto from_tuned = [&](const Diagnostic& d) { return d.source == util::printable(layers.tuned_path); };
  if (layers.tuned_text && std::any_of(result.errors.begin(), result.errors.end(), from_tuned)) {
    std::vector<Diagnostic> tuned_errors;
    std::copy_if(result.errors.begin(), result.errors.end(), std::back_inserter(tuned_errors), from_tuned);
    layers.tuned_text.reset();
    result = LoadResult{};
    result.tuned_path = layers.tuned_path;
    result.tuned_errors = std::move(tuned_errors);
    load_layers(layers, images, result);
  }
  return result;
}

std::string print_defaults() {
  const Config defaults;
  std::ostringstream out;
  out << "# curtain configuration: every key, with its default.\n"
         "# Generated by `curtain config --print-defaults`. Keys you leave out keep their\n"
         "# default; unknown keys are errors. Override any key on the command line with\n"
         "# --set section.key=value.\n";
  std::string section;
  for (const Key& key : schema()) {
    const std::string s = section_of(key.name);
    if (s != section) {
      section = s;
      out << "\n[" << section << "]\n";
    }
    std::string help = key.help, kind = describe(key);
    help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
    kind[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(kind[0])));
    out << "# " << help << ". " << kind;
    if (key.rebuilds_cloth) out << ". Changing it rebuilds the cloth";
    out << ".\n" << leaf_of(key.name) << " = " << format_value(key.get(defaults)) << "\n";
  }
  // The [custom.<name>] tables have no defaults to print: one is shown commented out.
  Config example;
  out << "\n# A bridge curtain does not know, declared here (any number of tables up to " << input::InputDef::kMaxCustom
      << ",\n# each with its own name). Its keys and their defaults:\n# [custom.<name>]\n";
  for (const Key& key : custom_mapping_keys("name")) {
    out << "# " << leaf_of(key.name) << " = " << format_value(key.get(example)) << "    # " << key.help << "\n";
  }
  out << "\n# Projection mapping: one table per projector (at most " << render::RenderDef::kMaxOutputs
      << "), each the part of the world\n# it shows and its warp; none = one letterboxed window "
         "(docs/projection.md). Its keys and\n# their defaults (--set names them render.output.<n>.<key>, from 0):\n"
         "# [[render.output]]\n";
  for (const Key& key : output_keys(0)) {
    out << "# " << leaf_of(key.name) << " = " << format_value(key.get(example)) << "    # " << key.help << "\n";
  }
  return out.str();
}

std::string print_markdown_table() {
  const Config defaults;
  Config example;  // where the [custom.<name>] keys read their defaults
  std::ostringstream out;
  auto row = [&](const Key& key, const Config& c, const std::string& name) {
    std::string d = describe(key);
    std::string help = key.help;
    for (std::string* s : {&d, &help}) {
      for (std::size_t pos = 0; (pos = s->find('|', pos)) != std::string::npos; pos += 2) s->replace(pos, 1, "\\|");
    }
    out << "| `" << name << "` | `" << format_value(key.get(c)) << "` | " << d << " | " << help << " |\n";
  };
  out << "| key | default | type and range | meaning |\n|---|---|---|---|\n";
  for (const Key& key : schema()) row(key, defaults, key.name);
  // A [custom.<name>] table (a bridge curtain does not know) has these keys.
  for (const Key& key : custom_mapping_keys("name")) {
    row(key, example, "custom.<name>." + leaf_of(key.name));
  }
  // A [[render.output]] table (one per projector) has these; --set names them render.output.<n>.<key>.
  for (const Key& key : output_keys(0)) row(key, example, "render.output.<n>." + leaf_of(key.name));
  return out.str();
}

std::string print_effective(const LoadResult& loaded, const std::string& path) {
  std::ostringstream out;
  out << "# curtain's effective configuration: the defaults, then " << (path.empty() ? "no config file" : path);
  if (!loaded.tuned_path.empty()) {
    out << ", then the tuned values in " << loaded.tuned_path << (loaded.tuned_errors.empty() ? "" : " (left out)");
  }
  out << ", then --set.\n# Generated by `curtain config --print-effective`; each key says where its value was set.\n";
  auto line = [&](const Key& key, const std::string& name) {
    const auto it = loaded.set_at.find(name);
    out << leaf_of(name) << " = " << format_value(key.get(loaded.config)) << "    # "
        << (it == loaded.set_at.end() ? "default" : it->second) << "\n";
  };
  std::string section;
  for (const Key& key : schema()) {
    if (const std::string s = section_of(key.name); s != section) {
      section = s;
      out << "\n[" << section << "]\n";
    }
    line(key, key.name);
  }
  for (const input::CustomMappingDef& custom : loaded.config.input.custom) {
    out << "\n[custom." << custom.name << "]\n";
    for (const Key& key : custom_mapping_keys(custom.name)) line(key, key.name);
  }
  return out.str();
}

}  // namespace curtain::config
