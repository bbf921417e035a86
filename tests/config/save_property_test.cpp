// A property of the saver: for random valid TOML documents (standard tables, dotted keys
// at the top and under tables, quoted keys and table names, inline tables, tables only
// implied by deeper headers, headers with no keys, arrays of tables, multi-line arrays
// and strings, comments and strings full of '#', quotes and backslashes, CRLF, no final
// newline, a byte order mark) and random changes (values replaced, keys added to every
// kind of table, new tables), the text written reads back as exactly the old values with
// the changed ones set, or the saver refused and the file is byte for byte as it was.
// Read back by toml++ (what curtain reads with) and by Python's tomllib, a second,
// strict reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "curtain/config/save.hpp"
#include "tests/support/process.hpp"

namespace curtain::config {
namespace {

using KeyPath = std::vector<std::string>;
using Rng = std::mt19937;

constexpr int kCases = 1000;
constexpr int kSavedThroughFiles = 50;  // every 50th accepted case also goes through save_keys (a file, synced)

bool chance(Rng& rng, double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p; }
std::size_t pick(Rng& rng, std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); }
template <typename T>
const T& one_of(Rng& rng, const std::vector<T>& v) {
  return v[pick(rng, v.size())];
}

bool is_bare(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::string hex(const std::string& s) {
  std::string out;
  char b[3];
  for (const char c : s) {
    std::snprintf(b, sizeof b, "%02x", static_cast<unsigned char>(c));
    out += b;
  }
  return out;
}

// ---- What a document reads as: "path=canon" lines, path parts bare or <hex>.

std::string label(const std::string& part) { return is_bare(part) ? part : "<" + hex(part) + ">"; }
std::string label(const KeyPath& path) {
  std::string out;
  for (const std::string& p : path) out += (out.empty() ? "" : ".") + label(p);
  return out;
}

std::string float_canon(double d) {
  if (std::isnan(d)) return "f:nan";
  char b[40];
  std::snprintf(b, sizeof b, "f:%.17g", d);
  return b;
}

using Reads = std::map<std::string, std::string>;  // path -> canon

void flatten(const toml::node& n, const std::string& path, Reads& out) {
  if (const toml::table* t = n.as_table()) {
    out[path] = "{}";
    for (auto&& [k, v] : *t) flatten(v, path + (path.empty() ? "" : ".") + label(std::string(k.str())), out);
  } else if (const toml::array* a = n.as_array()) {
    out[path] = "[" + std::to_string(a->size()) + "]";
    for (std::size_t i = 0; i < a->size(); ++i) flatten(*a->get(i), path + "[" + std::to_string(i) + "]", out);
  } else if (const auto* i = n.as_integer()) {
    out[path] = "i:" + std::to_string(i->get());
  } else if (const auto* f = n.as_floating_point()) {
    out[path] = float_canon(f->get());
  } else if (const auto* b = n.as_boolean()) {
    out[path] = std::string("b:") + (b->get() ? "true" : "false");
  } else if (const auto* s = n.as_string()) {
    out[path] = "s:" + hex(s->get());
  } else {
    out[path] = "other";
  }
}

std::string joined(const Reads& r) {
  std::string out;
  for (const auto& [p, c] : r) out += (out.empty() ? "" : "\x1f") + p + "=" + c;
  return out;
}

// ---- Values: how they may be written, and what they read as (relative paths).

struct Val {
  std::string line;   // on one line
  std::string multi;  // over several lines, or the same as `line`
  Reads reads;        // "" for the value itself, "[i]..." for elements
};

Val scalar(std::string text, std::string canon) { return Val{text, text, Reads{{"", std::move(canon)}}}; }

Val make_integer(Rng& rng) {
  const long long n = static_cast<long long>(pick(rng, 40001)) - 20000;
  std::string text = std::to_string(n);
  switch (pick(rng, 6)) {
    case 0:
      if (n >= 0) text = "+" + text;
      break;
    case 1: {
      const std::string digits = std::to_string(n < 0 ? -n : n);
      std::string grouped;
      for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) grouped += '_';
        grouped += digits[i];
      }
      text = (n < 0 ? "-" : "") + grouped;
      break;
    }
    case 2:
      if (n >= 0) {
        char b[32];
        std::snprintf(b, sizeof b, chance(rng, 0.5) ? "0x%llx" : "0x%llX", static_cast<unsigned long long>(n));
        text = b;
      }
      break;
    case 3:
      if (n >= 0) {
        char b[32];
        std::snprintf(b, sizeof b, "0o%llo", static_cast<unsigned long long>(n));
        text = b;
      }
      break;
    case 4:
      if (n >= 0) {
        std::string bits;
        for (long long v = n; v > 0; v /= 2) bits.insert(bits.begin(), char('0' + v % 2));
        text = "0b" + (bits.empty() ? "0" : bits);
      }
      break;
    default:
      break;
  }
  return scalar(text, "i:" + std::to_string(n));
}

Val make_float(Rng& rng) {
  if (chance(rng, 0.08)) {
    const std::vector<std::pair<std::string, double>> special = {
        {"inf", INFINITY}, {"+inf", INFINITY}, {"-inf", -INFINITY}, {"nan", NAN}, {"+nan", NAN}, {"-0.0", -0.0}};
    const auto& [text, value] = one_of(rng, special);
    return scalar(text, float_canon(value));
  }
  const double d = (static_cast<double>(pick(rng, 8001)) - 4000.0) / 8.0;  // exact in binary and in 3 decimals
  char b[64];
  std::snprintf(b, sizeof b, chance(rng, 0.7) ? "%.3f" : "%.6e", d);
  return scalar(b, float_canon(d));
}

// A string with the characters that break hand-made TOML readers.
Val make_string(Rng& rng, bool newlines) {
  static const std::vector<std::string> pieces = {"a",   "Z", "#",  "\"",    "\\",  "é",   "☂",  " ", "'",
                                                  "[x]", "=", "\t", "k = 1", "# c", "\\n", "]]", "{", "}"};
  std::string content;
  for (std::size_t n = pick(rng, 6); n > 0; --n)
    content += newlines && chance(rng, 0.15) ? "\n[fake]\n" : one_of(rng, pieces);
  auto basic = [&](bool multi) {
    std::string out;
    for (const char c : content) {
      if (c == '"')
        out += "\\\"";
      else if (c == '\\')
        out += "\\\\";
      else if (c == '\n')
        out += multi ? "\n" : "\\n";
      else if (c == '\t' && chance(rng, 0.5))
        out += "\\t";
      else
        out += c;
    }
    return multi ? "\"\"\"\n" + out + "\"\"\"" : "\"" + out + "\"";
  };
  const bool literal_ok = content.find('\'') == std::string::npos;
  const bool one_line_literal = literal_ok && content.find('\n') == std::string::npos;
  Val v{chance(rng, 0.5) && one_line_literal ? "'" + content + "'" : basic(false), "",
        Reads{{"", "s:" + hex(content)}}};
  v.multi = !chance(rng, 0.5) ? v.line : literal_ok && chance(rng, 0.5) ? "'''\n" + content + "'''" : basic(true);
  return v;
}

Val make_value(Rng& rng, bool newlines, int depth = 0);

Val make_array(Rng& rng, bool newlines, int depth) {
  Val v;
  const std::size_t n = pick(rng, 5);
  std::vector<Val> elements;
  for (std::size_t i = 0; i < n; ++i) elements.push_back(make_value(rng, false, depth + 1));
  v.reads[""] = "[" + std::to_string(n) + "]";
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& [p, c] : elements[i].reads) v.reads["[" + std::to_string(i) + "]" + p] = c;
  }
  const std::string sep = chance(rng, 0.5) ? ", " : ",";
  v.line = chance(rng, 0.5) ? "[" : "[ ";
  for (std::size_t i = 0; i < n; ++i) v.line += (i ? sep : "") + elements[i].line;
  v.line += (n > 0 && chance(rng, 0.2) ? ",]" : "]");
  if (!newlines || chance(rng, 0.4)) {
    v.multi = v.line;
    return v;
  }
  v.multi = "[\n";
  for (std::size_t i = 0; i < n; ++i) {
    v.multi += "    " + elements[i].line + (i + 1 < n || chance(rng, 0.5) ? "," : "");
    v.multi += chance(rng, 0.3) ? "  # [not.a] = \"table\"\n" : "\n";
  }
  if (n == 0) v.multi += "  # empty\n";
  v.multi += "]";
  return v;
}

Val make_value(Rng& rng, bool newlines, int depth) {
  switch (pick(rng, depth == 0 ? 6 : 5)) {
    case 0:
      return make_integer(rng);
    case 1:
      return make_float(rng);
    case 2: {
      const bool b = chance(rng, 0.5);
      return scalar(b ? "true" : "false", b ? "b:true" : "b:false");
    }
    case 3:
    case 4:
      return make_string(rng, newlines);
    default:
      return make_array(rng, newlines, depth);
  }
}

// ---- Documents.

enum class Style { header, dotted, inline_table, implied };

struct Table {
  Style style = Style::header;
  std::vector<std::pair<std::string, Val>> values;
  std::vector<std::pair<std::string, Table>> tables;
  bool has(const std::string& name) const {
    return std::any_of(values.begin(), values.end(), [&](const auto& v) { return v.first == name; }) ||
           std::any_of(tables.begin(), tables.end(), [&](const auto& t) { return t.first == name; });
  }
  bool has_statements() const {
    return !values.empty() || std::any_of(tables.begin(), tables.end(), [](const auto& t) {
      return t.second.style == Style::dotted || t.second.style == Style::inline_table;
    });
  }
  bool has_sections() const {
    return std::any_of(tables.begin(), tables.end(), [](const auto& t) {
      return t.second.style == Style::header || t.second.style == Style::implied;
    });
  }
};

const std::vector<std::string> kValueNames = {"x_min",   "x_max", "rows", "spacing", "width", "transform",
                                              "enabled", "note",  "a",    "b",       "c d",   "é",
                                              "x.y",     "1",     "-",    "port"};
const std::vector<std::string> kTableNames = {"cloth",  "world", "mapping", "kinectv2", "tuio", "render",
                                              "custom", "hands", "p q",     "ü",        "t.u",  "0"};
const std::vector<std::string> kFreshNames = {"k_new", "new key", "ñ", "z-9", "_", "42", "spacing", "transform"};

std::string fresh_name(Rng& rng, const std::vector<std::string>& pool, const Table& in) {
  for (int tries = 0; tries < 20; ++tries) {
    const std::string& n = one_of(rng, pool);
    if (!in.has(n)) return n;
  }
  for (int i = 0;; ++i) {
    const std::string n = "n" + std::to_string(i);
    if (!in.has(n)) return n;
  }
}

// Styles a child may have under a table of `parent` style; normalised so every table is
// written somewhere (a dotted table has a line, an implied one a deeper header).
Table make_table(Rng& rng, Style style, int depth, bool newlines) {
  Table t;
  t.style = style;
  if (style != Style::implied) {
    for (std::size_t n = pick(rng, 4); n > 0; --n) {
      t.values.emplace_back(fresh_name(rng, kValueNames, t), make_value(rng, newlines && style != Style::inline_table));
    }
  }
  if (depth < 3) {
    for (std::size_t n = pick(rng, 3) + (style == Style::implied ? 1 : 0); n > 0; --n) {
      Style child = Style::inline_table;
      if (style != Style::inline_table) {
        const std::vector<Style> allowed =
            style == Style::implied
                ? std::vector<Style>{Style::header, Style::implied}
                : std::vector<Style>{Style::header, Style::dotted, Style::inline_table, Style::implied};
        child = one_of(rng, allowed);
      }
      const std::string name = fresh_name(rng, kTableNames, t);
      t.tables.emplace_back(name, make_table(rng, child, depth + 1, newlines));
    }
  }
  if (t.style == Style::implied && (t.has_statements() || !t.has_sections())) t.style = Style::header;
  if (t.style == Style::dotted && !t.has_statements())
    t.style = t.has_sections() ? Style::implied : Style::inline_table;
  return t;
}

std::string key_part(Rng& rng, const std::string& name) {
  const bool literal_ok = name.find('\'') == std::string::npos;
  if (is_bare(name) && chance(rng, 0.7)) return name;
  if (literal_ok && chance(rng, 0.4)) return "'" + name + "'";
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string key_of(Rng& rng, const KeyPath& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out += chance(rng, 0.15) ? " . " : ".";
    out += key_part(rng, parts[i]);
  }
  return out;
}

std::string comment(Rng& rng) {
  static const std::vector<std::string> texts = {"# a comment", "# [fake.header]", "#x = 1", "# \"quoted\" = 'x'",
                                                 "#",           "# [[items]]"};
  return one_of(rng, texts);
}

std::string inline_text(Rng& rng, const Table& t);

// The `name = value` items of an inline table, dotted children spelt out.
void inline_items(Rng& rng, const Table& t, const KeyPath& prefix, std::vector<std::string>& items) {
  for (const auto& [name, v] : t.values)
    items.push_back(key_of(rng,
                           [&] {
                             KeyPath p = prefix;
                             p.push_back(name);
                             return p;
                           }()) +
                    " = " + v.line);
  for (const auto& [name, child] : t.tables) {
    KeyPath p = prefix;
    p.push_back(name);
    if (child.has_statements() && chance(rng, 0.4)) {
      inline_items(rng, child, p, items);
    } else {
      items.push_back(key_of(rng, p) + " = " + inline_text(rng, child));
    }
  }
}

std::string inline_text(Rng& rng, const Table& t) {
  std::vector<std::string> items;
  inline_items(rng, t, {}, items);
  if (items.empty()) return chance(rng, 0.5) ? "{}" : "{ }";
  std::shuffle(items.begin(), items.end(), rng);
  std::string out = "{ ";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out + " }";
}

struct Section {
  KeyPath path;
  const Table* table;
};

struct Writer {
  Rng& rng;
  std::string text;

  void line(const std::string& l) {
    if (chance(rng, 0.12)) text += comment(rng) + "\n";
    if (chance(rng, 0.08)) text += "\n";
    text += l + "\n";
  }
  std::string trailing() { return chance(rng, 0.25) ? "  " + comment(rng) : ""; }
  std::string indent() { return chance(rng, 0.2) ? (chance(rng, 0.5) ? "  " : "\t") : ""; }
  std::string equals() { return one_of(rng, std::vector<std::string>{" = ", "=", "  =  ", " =\t"}); }

  // The lines of a section for table `t`, its keys relative to the section by `prefix`.
  void statements(const Table& t, const KeyPath& prefix, const KeyPath& path, std::vector<Section>& sections) {
    std::vector<std::size_t> order(t.values.size() + t.tables.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    for (const std::size_t i : order) {
      if (i < t.values.size()) {
        const auto& [name, v] = t.values[i];
        KeyPath key = prefix;
        key.push_back(name);
        line(indent() + key_of(rng, key) + equals() + (chance(rng, 0.5) ? v.multi : v.line) + trailing());
        continue;
      }
      const auto& [name, child] = t.tables[i - t.values.size()];
      KeyPath key = prefix, child_path = path;
      key.push_back(name);
      child_path.push_back(name);
      if (child.style == Style::dotted) {
        statements(child, key, child_path, sections);
      } else if (child.style == Style::inline_table) {
        line(indent() + key_of(rng, key) + equals() + inline_text(rng, child) + trailing());
      } else {
        sections.push_back(Section{child_path, &child});
      }
    }
  }

  void section(const Section& s) {
    std::vector<Section> deeper;
    if (s.table->style == Style::header) {
      const std::string pad = chance(rng, 0.2) ? " " : "";
      line("[" + pad + key_of(rng, s.path) + pad + "]" + trailing());
      statements(*s.table, {}, s.path, deeper);
    } else {  // implied: only deeper headers
      for (const auto& [name, child] : s.table->tables) {
        KeyPath p = s.path;
        p.push_back(name);
        deeper.push_back(Section{p, &child});
      }
    }
    for (const Section& d : deeper) section(d);
  }
};

struct Document {
  std::string text;
  Reads reads;
  std::set<KeyPath> tables;  // every table (the top level too), by path
  std::set<KeyPath> values;  // every value outside arrays of tables
};

void record(const Table& t, const KeyPath& path, Document& d) {
  d.tables.insert(path);
  d.reads[label(path)] = "{}";
  for (const auto& [name, v] : t.values) {
    KeyPath p = path;
    p.push_back(name);
    d.values.insert(p);
    for (const auto& [suffix, canon] : v.reads) d.reads[label(p) + suffix] = canon;
  }
  for (const auto& [name, child] : t.tables) {
    KeyPath p = path;
    p.push_back(name);
    record(child, p, d);
  }
}

Document make_document(Rng& rng) {
  const bool crlf = chance(rng, 0.2);
  Table root = make_table(rng, Style::header, 0, !crlf);
  Writer w{rng, chance(rng, 0.05) ? "\xEF\xBB\xBF" : ""};
  if (chance(rng, 0.3)) w.text += "# " + std::string("curtain site config\n");
  std::vector<Section> sections;
  w.statements(root, {}, {}, sections);
  Document d;
  record(root, {}, d);
  // An array of tables among the sections: never a key's place, always kept.
  const std::size_t array_at = chance(rng, 0.3) ? pick(rng, sections.size() + 1) : std::string::npos;
  for (std::size_t i = 0; i <= sections.size(); ++i) {
    if (i == array_at && !root.has("items")) {
      const std::size_t n = 1 + pick(rng, 2);
      d.reads["items"] = "[" + std::to_string(n) + "]";
      for (std::size_t e = 0; e < n; ++e) {
        w.line("[[items]]" + w.trailing());
        d.reads["items[" + std::to_string(e) + "]"] = "{}";
        const Val v = make_value(rng, !crlf);
        w.line("value" + w.equals() + v.multi);
        for (const auto& [suffix, canon] : v.reads) d.reads["items[" + std::to_string(e) + "].value" + suffix] = canon;
      }
    }
    if (i < sections.size()) w.section(sections[i]);
  }
  d.text = std::move(w.text);
  if (crlf) {
    std::string out;
    for (const char c : d.text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
    d.text = std::move(out);
  }
  if (chance(rng, 0.2) && !d.text.empty() && d.text.back() == '\n') {
    d.text.pop_back();
    if (!d.text.empty() && d.text.back() == '\r') d.text.pop_back();
  }
  return d;
}

// ---- Changes.

bool addressable(const KeyPath& p) {
  return std::none_of(p.begin(), p.end(), [](const std::string& s) { return s.find('.') != std::string::npos; });
}

std::string dotted(const KeyPath& p) {
  std::string out;
  for (const std::string& s : p) out += (out.empty() ? "" : ".") + s;
  return out;
}

struct ChangeKinds {
  int replaced = 0;    // a value that was there
  int added = 0;       // a new key in a table that was there
  int new_tables = 0;  // a key that needs tables that were not there
};

// A key the saver can write (a value, or a new key in a table, or in new tables under one),
// and the document's reads after it.
std::pair<std::string, std::string> make_change(Rng& rng, Document& d, ChangeKinds& kinds) {
  std::vector<KeyPath> values, tables;
  for (const KeyPath& p : d.values) {
    if (addressable(p)) values.push_back(p);
  }
  for (const KeyPath& p : d.tables) {
    if (addressable(p)) tables.push_back(p);
  }
  KeyPath key;
  const std::size_t kind = pick(rng, 3);
  if (kind == 0 && !values.empty()) {
    key = one_of(rng, values);
  } else {
    key = one_of(rng, tables);
    const bool top = key.empty();
    Table names;  // the names already in that table
    auto in_table = [&](const KeyPath& p) {
      return p.size() == key.size() + 1 && std::equal(key.begin(), key.end(), p.begin());
    };
    for (const KeyPath& p : d.values) {
      if (in_table(p)) names.values.emplace_back(p.back(), Val{});
    }
    for (const KeyPath& p : d.tables) {
      if (in_table(p)) names.values.emplace_back(p.back(), Val{});
    }
    key.push_back(fresh_name(rng, kFreshNames, names));
    if (kind == 2 || (top && chance(rng, 0.5))) key.push_back(one_of(rng, kFreshNames));
  }
  const Val v = make_value(rng, false);
  const std::string where = label(key);
  for (auto it = d.reads.begin(); it != d.reads.end();) {
    const bool under = it->first == where || (it->first.rfind(where + "[", 0) == 0);
    it = under ? d.reads.erase(it) : std::next(it);
  }
  const bool was_there = d.values.count(key) > 0;
  bool made_tables = false;
  for (std::size_t i = 1; i < key.size(); ++i) {
    const KeyPath t(key.begin(), key.begin() + static_cast<std::ptrdiff_t>(i));
    if (d.tables.insert(t).second) {
      d.reads[label(t)] = "{}";
      made_tables = true;
    }
  }
  ++(was_there ? kinds.replaced : made_tables ? kinds.new_tables : kinds.added);
  d.values.insert(key);
  for (const auto& [suffix, canon] : v.reads) d.reads[where + suffix] = canon;
  return {dotted(key), v.line};
}

std::optional<Reads> toml_reads(const std::string& text, std::string& error) {
  try {
    Reads r;
    flatten(toml::parse(text), "", r);
    return r;
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << e;
    error = s.str();
    return std::nullopt;
  }
}

void write_bytes(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// tomllib's reading of every document in a file of "name size\n" + size bytes records, as
// "name\tok\treads" or "name\terror\twhy" lines.
const char* const kTomllibReads = R"(
import math, sys, tomllib
BARE = set('abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-')
def label(k): return k if k and set(k) <= BARE else '<' + k.encode().hex() + '>'
def flat(v, path, out):
    if isinstance(v, dict):
        out[path] = '{}'
        for k, x in v.items(): flat(x, (path + '.' if path else '') + label(k), out)
    elif isinstance(v, list):
        out[path] = '[%d]' % len(v)
        for i, x in enumerate(v): flat(x, path + '[%d]' % i, out)
    elif isinstance(v, bool): out[path] = 'b:' + ('true' if v else 'false')
    elif isinstance(v, int): out[path] = 'i:%d' % v
    elif isinstance(v, float): out[path] = 'f:nan' if math.isnan(v) else 'f:%.17g' % v
    elif isinstance(v, str): out[path] = 's:' + v.encode().hex()
    else: out[path] = 'other'
data, at = open(sys.argv[1], 'rb').read(), 0
while at < len(data):
    end = data.index(b'\n', at)
    name, size = data[at:end].decode().split(' ')
    text, at = data[end + 1:end + 1 + int(size)], end + 1 + int(size)
    try:
        doc = tomllib.loads(text.decode('utf-8-sig'))
    except Exception as e:
        print(name + '\terror\t' + str(e).replace('\n', ' ')); continue
    out = {}; flat(doc, '', out)
    print(name + '\tok\t' + '\x1f'.join(p + '=' + c for p, c in sorted(out.items())))
)";

std::string case_text(const std::string& text, const KeyChanges& changes) {
  std::string s = "--- changes:\n";
  for (const auto& [k, v] : changes) s += k + " = " + v + "\n";
  return s + "--- text:\n" + text + "\n---";
}

TEST(ConfigSaveProperty, RandomLayoutsAndKeysReadBackAsTheOldValuesWithTheNewOnesOrAreRefusedUntouched) {
  const std::string dir = testing::unique_path("config-save-property", "files");
  std::filesystem::create_directories(dir);
  std::string for_python;                             // every document before and after
  std::map<std::string, std::string> python_expects;  // its name -> joined reads
  auto for_tomllib = [&](const std::string& name, const std::string& text, const Reads& reads) {
    for_python += name + " " + std::to_string(text.size()) + "\n" + text;
    python_expects[name] = joined(reads);
  };
  int refused = 0, accepted = 0, through_files = 0;
  ChangeKinds kinds;
  for (int n = 0; n < kCases; ++n) {
    Rng rng(static_cast<Rng::result_type>(n));
    Document d = make_document(rng);
    std::string error;
    const std::optional<Reads> before = toml_reads(d.text, error);
    ASSERT_TRUE(before) << "case " << n << ": the generator wrote invalid TOML: " << error << "\n" << d.text;
    ASSERT_EQ(joined(*before), joined(d.reads)) << "case " << n << ": the generator's model\n" << d.text;
    const std::string name = "case-" + std::to_string(n);
    for_tomllib(name + ".before", d.text, d.reads);

    const std::string original = d.text;
    KeyChanges changes;
    for (std::size_t k = 1 + pick(rng, 3); k > 0; --k) changes.push_back(make_change(rng, d, kinds));
    const TextUpdate u = update_toml_text(original, changes);
    if (!u.ok) {
      ++refused;
      ADD_FAILURE() << "case " << n << " refused: " << u.error << "\n" << case_text(original, changes);
      const std::string path = dir + "/" + name + ".toml";
      write_bytes(path, original);
      EXPECT_FALSE(save_keys(path, changes).ok);
      EXPECT_EQ(testing::read_file(path), original) << "case " << n << ": a refusal changed the file";
      continue;
    }
    ++accepted;
    const std::optional<Reads> after = toml_reads(u.text, error);
    ASSERT_TRUE(after) << "case " << n << ": the saver wrote invalid TOML: " << error << "\n"
                       << case_text(u.text, changes);
    ASSERT_EQ(joined(*after), joined(d.reads)) << "case " << n << "\n"
                                               << case_text(original, changes) << "\n--- written:\n"
                                               << u.text;
    for_tomllib(name + ".after", u.text, d.reads);
    if (n % kSavedThroughFiles == 0) {
      const std::string path = dir + "/" + name + ".toml";
      write_bytes(path, original);
      const SaveResult r = save_keys(path, changes);
      ASSERT_TRUE(r.ok) << r.error;
      EXPECT_EQ(testing::read_file(path), u.text);
      ++through_files;
    }
  }
  std::printf(
      "saver property: %d layouts, %d saved (%d through files), %d refused (%.2f %%); changes: %d values "
      "replaced, %d keys added to tables, %d keys in new tables\n",
      kCases, accepted, through_files, refused, 100.0 * refused / kCases, kinds.replaced, kinds.added,
      kinds.new_tables);
  RecordProperty("refused", refused);

  // The same files through a second, strict reader.
  write_bytes(dir + "/documents", for_python);
  const testing::ProcessResult py =
      testing::run_process({"python3", "-c", kTomllibReads, dir + "/documents"}, std::chrono::seconds(60));
  ASSERT_EQ(py.exit_code, 0) << "python3 with tomllib (3.11+) reads the files: " << py.err;
  std::istringstream lines(py.out);
  std::size_t checked = 0;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t tab1 = line.find('\t'), tab2 = line.find('\t', tab1 + 1);
    ASSERT_NE(tab2, std::string::npos) << line;
    const std::string file = line.substr(0, tab1), status = line.substr(tab1 + 1, tab2 - tab1 - 1);
    EXPECT_EQ(status, "ok") << file << ": " << line.substr(tab2 + 1);
    if (status == "ok") {
      EXPECT_EQ(line.substr(tab2 + 1), python_expects[file]) << file;
    }
    ++checked;
  }
  EXPECT_EQ(checked, python_expects.size());
}

}  // namespace
}  // namespace curtain::config
