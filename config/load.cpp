#include "config/load.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <toml++/toml.h>

#include "config/schema.hpp"

namespace curtain::config {

namespace {

// Where each key was last set, so rules between keys can point at a line.
using Origins = std::map<std::string, Diagnostic, std::less<>>;

Diagnostic at(const std::string& source, const toml::source_region& region, std::string message) {
  return Diagnostic{source, static_cast<int>(region.begin.line), static_cast<int>(region.begin.column),
                    std::move(message)};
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
    if (key.kind == Kind::integer_list) {
      std::vector<std::int64_t> out;
      for (const toml::node& e : *arr) {
        auto i = e.as_integer();
        if (!i) return std::nullopt;
        out.push_back(i->get());
      }
      return Value{out};
    }
  }
  return std::nullopt;
}

std::string unknown_key_message(const std::string& name) {
  std::string msg = "unknown key '" + name + "'";
  if (const std::string s = suggest_key(name); !s.empty()) msg += "; did you mean '" + s + "'?";
  return msg;
}

// Sets one key from a TOML node, or reports why not.
void set_from_node(const std::string& name, const toml::node& node, const std::string& source,
                   const toml::source_region& key_region, Config& config,
                   std::vector<Diagnostic>& errors, Origins* origins) {
  const Key* key = find_key(name);
  if (!key) {
    errors.push_back(at(source, key_region, unknown_key_message(name)));
    return;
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
  key->set(config, *value);
  if (origins) (*origins)[name] = at(source, node.source(), "");
}

void walk(const toml::table& table, const std::string& prefix, const std::string& source,
          Config& config, std::vector<Diagnostic>& errors, Origins* origins) {
  for (auto&& [k, node] : table) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const toml::source_region& key_region = k.source();
    if (const toml::table* sub = node.as_table()) {
      if (find_key(name)) {
        errors.push_back(at(source, key_region, name + ": expected a value, not a table"));
      } else if (is_section(name)) {
        walk(*sub, name, source, config, errors, origins);
      } else {
        errors.push_back(at(source, key_region, "unknown table [" + name + "]" +
                                                    [&] {
                                                      const std::string s = suggest_key(name);
                                                      return s.empty() ? std::string{} : "; did you mean '" + s + "'?";
                                                    }()));
      }
      continue;
    }
    if (!find_key(name) && is_section(name)) {
      errors.push_back(at(source, key_region, "'" + name + "' is a table; give its keys, e.g. [" + name + "]"));
      continue;
    }
    set_from_node(name, node, source, key_region, config, errors, origins);
  }
}

void apply_toml_impl(std::string_view text, const std::string& source, Config& config,
                     std::vector<Diagnostic>& errors, Origins* origins) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    errors.push_back(at(source, e.source(), std::string(e.description())));
    return;
  }
  walk(table, "", source, config, errors, origins);
}

void apply_assignment_impl(std::string_view assignment, Config& config,
                           std::vector<Diagnostic>& errors, Origins* origins) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    errors.push_back(Diagnostic{"--set", 0, 0, "expected key=value, got '" + std::string(assignment) + "'"});
    return;
  }
  std::string name(assignment.substr(0, eq));
  while (!name.empty() && name.back() == ' ') name.pop_back();
  const std::string text(assignment.substr(eq + 1));
  const Key* key = find_key(name);
  if (!key) {
    errors.push_back(Diagnostic{"--set", 0, 0, unknown_key_message(name)});
    return;
  }
  // The value is TOML when it parses as TOML, else a plain string (so cloth.pin=top works).
  std::optional<Value> value;
  try {
    const toml::table t = toml::parse("v = " + text);
    if (const toml::node* node = t.get("v")) value = to_value(*node, *key);
    if (!value) {
      errors.push_back(Diagnostic{"--set", 0, 0, name + ": expected " + describe(*key) + ", got " + text});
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

void validate_impl(const Config& c, std::vector<Diagnostic>& errors, const Origins* origins) {
  auto fail = [&](const std::string& key, std::string message) {
    Diagnostic d{"config", 0, 0, key + ": " + std::move(message)};
    if (origins) {
      if (auto it = origins->find(key); it != origins->end()) {
        d.source = it->second.source;
        d.line = it->second.line;
        d.column = it->second.column;
      }
    }
    errors.push_back(std::move(d));
  };
  const auto& s = c.sim;
  if (s.tear.enabled && !(s.tear.distance > s.cloth.spacing)) {
    fail("tear.distance", "must exceed cloth.spacing (" + format_value(Value{double{s.cloth.spacing}}) +
                              "), or every link tears at rest");
  }
  if (!(s.world.width > 2 * s.world.margin)) fail("world.margin", "leaves no room: world.width must exceed twice the margin");
  if (!(s.world.height > 2 * s.world.margin)) fail("world.margin", "leaves no room: world.height must exceed twice the margin");
  if (static_cast<double>(s.cloth.columns) * s.cloth.rows > 16.0 * 1024 * 1024) {
    fail("cloth.columns", "cloth.columns × cloth.rows must not exceed 16,777,216 particles");
  }
  for (std::size_t i = 0; i < input::kOscDialects.size(); ++i) {
    const auto& m = c.input.mappings[i];
    const std::string p = std::string("mapping.") + input::dialect_name(input::kOscDialects[i]) + ".";
    if (m.x_min == m.x_max) fail(p + "x_max", "must differ from x_min");
    if (m.y_min == m.y_max) fail(p + "y_max", "must differ from y_min");
    if (m.gate != input::GateMode::none && !(m.gate_min_m < m.gate_max_m)) fail(p + "gate_max_m", "must exceed gate_min_m");
  }
}

std::string section_of(const std::string& name) { return name.substr(0, name.rfind('.')); }
std::string leaf_of(const std::string& name) { return name.substr(name.rfind('.') + 1); }

}  // namespace

std::string Diagnostic::str() const {
  if (line > 0) return source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  return source + ": " + message;
}

void apply_toml(std::string_view text, const std::string& source, Config& config,
                std::vector<Diagnostic>& errors) {
  apply_toml_impl(text, source, config, errors, nullptr);
}

void apply_assignment(std::string_view assignment, Config& config, std::vector<Diagnostic>& errors) {
  apply_assignment_impl(assignment, config, errors, nullptr);
}

void validate(const Config& config, std::vector<Diagnostic>& errors) {
  validate_impl(config, errors, nullptr);
}

LoadResult load(const std::string& path, const std::vector<std::string>& assignments) {
  LoadResult result;
  Origins origins;
  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      result.errors.push_back(Diagnostic{path, 0, 0, "cannot read the config file"});
      return result;
    }
    std::stringstream text;
    text << in.rdbuf();
    apply_toml_impl(text.str(), path, result.config, result.errors, &origins);
  }
  for (const std::string& a : assignments) apply_assignment_impl(a, result.config, result.errors, &origins);
  if (result.errors.empty()) validate_impl(result.config, result.errors, &origins);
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
  return out.str();
}

std::string print_markdown_table() {
  const Config defaults;
  std::ostringstream out;
  out << "| key | default | type and range | meaning |\n|---|---|---|---|\n";
  for (const Key& key : schema()) {
    std::string d = describe(key);
    std::string help = key.help;
    for (std::string* s : {&d, &help}) {
      for (std::size_t pos = 0; (pos = s->find('|', pos)) != std::string::npos; pos += 2) s->replace(pos, 1, "\\|");
    }
    out << "| `" << key.name << "` | `" << format_value(key.get(defaults)) << "` | " << d << " | " << help << " |\n";
  }
  return out.str();
}

}  // namespace curtain::config
