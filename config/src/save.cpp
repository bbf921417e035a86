#include "curtain/config/save.hpp"

#include "curtain/util/printable.hpp"

#include <sys/stat.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <toml++/toml.h>

#include "curtain/config/load.hpp"
#include "curtain/config/schema.hpp"
#include "curtain/util/safe_write.hpp"

namespace curtain::config {

namespace {

using KeyPath = std::vector<std::string>;

// ---- Keys as TOML spells them.

bool is_bare_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

std::string key_part_text(std::string_view part) {
  if (!part.empty() && std::all_of(part.begin(), part.end(), is_bare_char)) return std::string(part);
  std::string out = "\"";
  for (const char c : part) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\u%04X", u);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Parts [from, to) of `key` as a dotted TOML key.
std::string key_text(const KeyPath& key, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t i = from; i < to; ++i) {
    if (i > from) out += '.';
    out += key_part_text(key[i]);
  }
  return out;
}

KeyPath split_key(const std::string& dotted) {
  KeyPath parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = dotted.find('.', start)) != std::string::npos; start = dot + 1) {
    parts.push_back(dotted.substr(start, dot - start));
  }
  parts.push_back(dotted.substr(start));
  return parts;
}

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xc0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xe0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  }
}

// Reads a dotted key (bare, "basic" with escapes, 'literal' parts) or a table header at a
// position of text toml++ has accepted: TOML's small grammar of keys, nothing else. It
// tells which key a line writes, so an insertion can use the same table.
class KeyReader {
 public:
  KeyReader(std::string_view text, std::size_t at) : t_(text), i_(at) {}

  void skip_space() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\t')) ++i_;
  }
  bool take(char c) {
    if (i_ >= t_.size() || t_[i_] != c) return false;
    ++i_;
    return true;
  }
  // The parts of a dotted key, and the spaces after it.
  std::optional<KeyPath> key() {
    KeyPath parts;
    for (;;) {
      skip_space();
      std::optional<std::string> part = simple_key();
      if (!part) return std::nullopt;
      parts.push_back(std::move(*part));
      skip_space();
      if (!take('.')) return parts;
    }
  }

 private:
  std::optional<std::string> simple_key() {
    if (take('\'')) {
      const std::size_t end = t_.find('\'', i_);
      if (end == std::string_view::npos) return std::nullopt;
      std::string s(t_.substr(i_, end - i_));
      i_ = end + 1;
      return s;
    }
    if (take('"')) return basic_string();
    const std::size_t start = i_;
    while (i_ < t_.size() && is_bare_char(t_[i_])) ++i_;
    if (i_ == start) return std::nullopt;
    return std::string(t_.substr(start, i_ - start));
  }

  std::optional<std::string> basic_string() {
    std::string s;
    while (i_ < t_.size() && t_[i_] != '"') {
      if (t_[i_] != '\\') {
        s += t_[i_++];
        continue;
      }
      if (++i_ >= t_.size()) return std::nullopt;
      const char e = t_[i_++];
      switch (e) {
        case 'b':
          s += '\b';
          break;
        case 't':
          s += '\t';
          break;
        case 'n':
          s += '\n';
          break;
        case 'f':
          s += '\f';
          break;
        case 'r':
          s += '\r';
          break;
        case '"':
          s += '"';
          break;
        case '\\':
          s += '\\';
          break;
        case 'u':
        case 'U': {
          const std::size_t digits = e == 'u' ? 4 : 8;
          if (i_ + digits > t_.size()) return std::nullopt;
          const std::string hex(t_.substr(i_, digits));
          if (hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) return std::nullopt;
          append_utf8(s, static_cast<std::uint32_t>(std::stoul(hex, nullptr, 16)));
          i_ += digits;
          break;
        }
        default:
          return std::nullopt;
      }
    }
    if (!take('"')) return std::nullopt;
    return s;
  }

  std::string_view t_;
  std::size_t i_;
};

// ---- Positions: toml++'s line:column (columns count code points) as byte offsets.

class TextMap {
 public:
  explicit TextMap(std::string_view text) : t_(text) {
    const bool bom = text.substr(0, 3) == "\xEF\xBB\xBF";  // toml++ does not count it
    starts_.push_back(bom ? 3 : 0);
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(i + 1);
    }
    const std::size_t first = text.find('\n');
    eol_ = first != std::string_view::npos && first > 0 && text[first - 1] == '\r' ? "\r\n" : "\n";
  }

  std::string_view text() const { return t_; }
  const std::string& eol() const { return eol_; }
  std::size_t lines() const { return starts_.size(); }
  std::size_t line_start(std::size_t line) const { return starts_[line - 1]; }
  // The offset of the line's '\n', or the text's end.
  std::size_t line_end(std::size_t line) const { return line < starts_.size() ? starts_[line] - 1 : t_.size(); }

  std::optional<std::size_t> offset(const toml::source_position& p) const {
    if (p.line < 1 || p.line > lines() || p.column < 1) return std::nullopt;
    std::size_t i = line_start(p.line);
    const std::size_t end = line_end(p.line);
    for (toml::source_index c = 1; c < p.column; ++c) {
      if (i >= end) return std::nullopt;
      ++i;
      while (i < t_.size() && (static_cast<unsigned char>(t_[i]) & 0xc0) == 0x80) ++i;
    }
    return i;
  }

  // Whether the text's last line holds nothing, so a new table needs no blank line.
  bool ends_blank() const {
    std::string_view body = t_;
    if (!body.empty() && body.back() == '\n') body.remove_suffix(1);
    const std::size_t nl = body.rfind('\n');
    const std::string_view last = nl == std::string_view::npos ? body : body.substr(nl + 1);
    return last.find_first_not_of(" \t\r") == std::string_view::npos;
  }

 private:
  std::string_view t_;
  std::vector<std::size_t> starts_;
  std::string eol_;
};

// ---- The document toml++ reads.

std::optional<toml::table> parse_toml(std::string_view text, std::string& error) {
  if (std::string problem = toml_limits_problem(text); !problem.empty()) {
    error = std::move(problem);
    return std::nullopt;
  }
  try {
    return toml::parse(text);
  } catch (const toml::parse_error& e) {
    error = std::to_string(e.source().begin.line) + ":" + std::to_string(e.source().begin.column) + ": " +
            std::string(e.description());
    return std::nullopt;
  }
}

bool before(const toml::source_position& a, const toml::source_position& b) {
  return a.line < b.line || (a.line == b.line && a.column < b.column);
}

// An array written as `key = [...]`, not an array of tables whose region starts at its
// first [[key]] header, before the key.
bool written_as_value(const toml::key& key, const toml::node& node) {
  return !before(node.source().begin, key.source().end);
}

// Lines that continue a value (a multi-line array or string), where a '[' opens no table.
void mark_value_lines(const toml::node& node, std::vector<bool>& inside) {
  if (const toml::table* t = node.as_table(); t && !t->is_inline()) {
    for (auto&& [k, v] : *t) mark_value_lines(v, inside);
    return;
  }
  if (const toml::array* a = node.as_array()) {
    const bool of_tables = std::any_of(a->begin(), a->end(),
                                       [](const toml::node& e) { return e.is_table() && !e.as_table()->is_inline(); });
    if (of_tables) {
      for (const toml::node& e : *a) mark_value_lines(e, inside);
      return;
    }
  }
  const toml::source_region& r = node.source();
  for (std::size_t line = r.begin.line + 1; line <= r.end.line && line < inside.size(); ++line) inside[line] = true;
}

struct Header {
  std::size_t line = 0;
  KeyPath table;
  bool array = false;  // [[table]]
};

std::vector<Header> headers(const TextMap& map, const toml::table& root) {
  std::vector<bool> inside(map.lines() + 1, false);
  mark_value_lines(root, inside);
  std::vector<Header> out;
  for (std::size_t line = 1; line <= map.lines(); ++line) {
    if (inside[line]) continue;
    KeyReader r(map.text(), map.line_start(line));
    r.skip_space();
    if (!r.take('[')) continue;
    Header h{line, {}, r.take('[')};
    std::optional<KeyPath> table = r.key();
    if (!table || !r.take(']') || (h.array && !r.take(']'))) continue;
    h.table = std::move(*table);
    out.push_back(std::move(h));
  }
  return out;
}

// ---- Planning one change: which bytes to replace, or where to insert a line.

struct Edit {
  std::size_t at = 0;
  std::size_t erase = 0;
  std::string insert;
};

// How far the key's path exists in the document: the deepest table it names, and the
// value itself when it is there. An inline table takes no keys from outside its braces,
// nor do the tables its dotted keys make (toml++ does not call those inline), so the
// deepest inline table on the way is where a new key must go.
struct Place {
  const toml::table* table = nullptr;
  std::size_t depth = 0;  // parts of the key that name `table`
  const toml::node* value = nullptr;
  const toml::table* in_braces = nullptr;  // the deepest inline table on the path
  std::size_t braces_depth = 0;
  // The key is in a table of an array of tables ([[name]]) that the file does not have
  // yet: the next one, appended at the end. `depth` then counts the index's part too.
  bool new_table_of_array = false;
  // Which [[name]] table of its array `table` is, when it is one (the n-th such header).
  std::optional<std::size_t> array_index;
};

// The arrays of tables whose keys the saver writes: "render.output.1.corners" is the key
// corners of the second [[render.output]] table (schema.hpp, output_keys).
const std::vector<KeyPath> kTableArrays = {{"render", "output"}};

// The index in `part` when the parts before it name one of kTableArrays.
std::optional<std::size_t> table_array_index(const KeyPath& key, std::size_t part) {
  if (part >= key.size() - 1) return std::nullopt;  // an index needs a key after it
  const bool listed = std::any_of(kTableArrays.begin(), kTableArrays.end(), [&](const KeyPath& array) {
    return array.size() == part && std::equal(array.begin(), array.end(), key.begin());
  });
  const std::string& digits = key[part];
  if (!listed || digits.empty() || digits.size() > 2 || (digits.size() > 1 && digits[0] == '0') ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return static_cast<std::size_t>(std::stoi(digits));
}

std::optional<Place> find_place(const toml::table& root, const KeyPath& key, std::string& why) {
  Place p{&root, 0, nullptr, nullptr, 0, false, std::nullopt};
  for (; p.depth < key.size(); ++p.depth) {
    const auto it = p.table->find(key[p.depth]);
    if (it == p.table->end()) {
      // In a listed array of tables that the file does not have: its first table, appended.
      for (std::size_t part = p.depth + 1; part < key.size(); ++part) {
        const auto index = table_array_index(key, part);
        if (!index) continue;
        if (*index != 0) {
          why = key_text(key, 0, part) + " has no tables in the file, so " + key_text(key, 0, key.size()) +
                " cannot be written (the first one is number 0)";
          return std::nullopt;
        }
        p.new_table_of_array = true;
        p.depth = part + 1;
        break;
      }
      return p;
    }
    const std::string name = key_text(key, 0, p.depth + 1);
    const toml::node& node = it->second;
    const bool table_array = node.is_array() && !written_as_value(it->first, node);
    if (const auto index = table_array ? table_array_index(key, p.depth + 1) : std::nullopt) {
      const toml::array& tables = *node.as_array();
      if (*index == tables.size()) {
        p.new_table_of_array = true;
        p.depth += 2;
        return p;
      }
      if (*index > tables.size() || !tables.get(*index)->is_table()) {
        why = name + " has " + std::to_string(tables.size()) + " tables in the file ([[" + name + "]]), so " +
              key_text(key, 0, key.size()) + " cannot be written";
        return std::nullopt;
      }
      p.table = tables.get(*index)->as_table();
      p.array_index = *index;
      ++p.depth;  // the index's part; the loop's step passes the array's name
      continue;
    }
    if (p.depth + 1 == key.size()) {
      if (node.is_table() || table_array) {
        why = name + " is " + (table_array ? "an array of tables" : "a table") + " in the file, not a value";
        return std::nullopt;
      }
      p.value = &node;
      return p;
    }
    if (node.is_table()) {
      p.table = node.as_table();
      if (p.table->is_inline()) {
        p.in_braces = p.table;
        p.braces_depth = p.depth + 1;
      }
      continue;
    }
    why = table_array ? name + " is an array of tables in the file ([[" + name +
                            "]]): " + key_text(key, 0, key.size()) + " does not say which of its tables"
                      : name + " is a value in the file, not a table";
    return std::nullopt;
  }
  return p;
}

// A key/value line through which keys of some table can be added: TOML lets a line add
// to a table only in the section that made it (its [header], or the section whose dotted
// keys made it), so the line's section must be that table or one above it.
struct Statement {
  std::size_t end_line = 0;  // where its value ends
  std::size_t section = 0;   // parts of the key that name its section's table
  std::string indent;
};

void consider_statement(const TextMap& map, const toml::node& value, const KeyPath& path, std::size_t depth,
                        std::optional<Statement>& last) {
  const toml::source_region& r = value.source();
  if (r.begin.line < 1 || r.begin.line > map.lines()) return;
  const std::size_t start = map.line_start(r.begin.line);
  KeyReader reader(map.text(), start);
  reader.skip_space();
  const std::string_view line = map.text().substr(start);
  const std::string indent(line.substr(0, line.find_first_not_of(" \t")));
  const std::optional<KeyPath> parts = reader.key();
  if (!parts || !reader.take('=') || parts->size() > path.size()) return;
  if (!std::equal(parts->rbegin(), parts->rend(), path.rbegin())) return;
  const std::size_t section = path.size() - parts->size();
  if (section > depth) return;  // written under a deeper [header]: not this table's section
  if (!last || r.end.line >= last->end_line) last = Statement{r.end.line, section, indent};
}

// The last such line under `table` (named by the first `depth` parts of `path`).
void last_statement(const TextMap& map, const toml::table& table, KeyPath& path, std::size_t depth,
                    std::optional<Statement>& last) {
  for (auto&& [k, node] : table) {
    path.emplace_back(k.str());
    if (const toml::table* sub = node.as_table(); sub && !sub->is_inline()) {
      last_statement(map, *sub, path, depth, last);
    } else if (!node.is_array() || written_as_value(k, node)) {
      consider_statement(map, node, path, depth, last);
    }
    path.pop_back();
  }
}

Edit after_line(const TextMap& map, std::size_t line, const std::string& statement) {
  const std::size_t end = map.line_end(line);
  if (end < map.text().size()) return Edit{end + 1, 0, statement + map.eol()};
  return Edit{end, 0, map.eol() + statement + map.eol()};
}

// A new [table] for `key`'s last part at the end; with `array`, `key` is the new table's
// own path with its index last, and the header is [[name]].
Edit new_table(const TextMap& map, const KeyPath& key, bool array = false) {
  const std::string_view t = map.text();
  std::string s;
  if (!t.empty() && t.back() != '\n') s += map.eol();
  if (!t.empty() && !map.ends_blank()) s += map.eol();
  const std::string name = key_text(key, 0, key.size() - 1);
  return Edit{t.size(), 0, s + (array ? "[[" + name + "]]" : "[" + name + "]") + map.eol()};
}

// A key at the top level, which has none yet: before the first table, or at the end.
Edit root_key(const TextMap& map, const toml::table& root, const std::string& statement) {
  const std::vector<Header> h = headers(map, root);
  if (!h.empty()) return Edit{map.line_start(h.front().line), 0, statement + map.eol()};
  const std::string_view t = map.text();
  return Edit{t.size(), 0, (!t.empty() && t.back() != '\n' ? map.eol() : "") + statement + map.eol()};
}

// Inside the braces of an inline table, which takes keys nowhere else.
std::optional<Edit> into_inline(const TextMap& map, const toml::table& table, const std::string& statement,
                                std::string& why) {
  const std::string_view t = map.text();
  const std::optional<std::size_t> end = map.offset(table.source().end);
  if (!end || *end == 0 || t[*end - 1] != '}') {
    why = "toml++ placed an inline table where its closing brace is not";
    return std::nullopt;
  }
  std::size_t at = *end - 1;
  while (at > 0 && (t[at - 1] == ' ' || t[at - 1] == '\t')) --at;
  if (at > 0 && t[at - 1] == '{') return Edit{at, 0, " " + statement + (at == *end - 1 ? " " : "")};
  return Edit{at, 0, ", " + statement};
}

std::optional<Edit> plan(const TextMap& map, const toml::table& root, const KeyPath& key, const std::string& value,
                         std::string& why) {
  const std::optional<Place> place = find_place(root, key, why);
  if (!place) return std::nullopt;
  if (place->value) {
    const std::optional<std::size_t> begin = map.offset(place->value->source().begin);
    const std::optional<std::size_t> end = map.offset(place->value->source().end);
    if (!begin || !end || *end < *begin) {
      why = "toml++ placed " + key_text(key, 0, key.size()) + " outside the text";
      return std::nullopt;
    }
    return Edit{*begin, *end - *begin, value};
  }
  const std::size_t depth = place->depth;
  auto statement = [&](std::size_t from) { return key_text(key, from, key.size()) + " = " + value; };
  if (place->new_table_of_array) {
    Edit e = new_table(map, KeyPath(key.begin(), key.begin() + static_cast<std::ptrdiff_t>(depth)), true);
    e.insert += statement(depth) + map.eol();
    return e;
  }
  if (place->in_braces) return into_inline(map, *place->in_braces, statement(place->braces_depth), why);
  if (depth == 0 && key.size() > 1) {
    Edit e = new_table(map, key);
    e.insert += statement(key.size() - 1) + map.eol();
    return e;
  }
  KeyPath path(key.begin(), key.begin() + static_cast<std::ptrdiff_t>(depth));
  std::optional<Statement> last;
  last_statement(map, *place->table, path, depth, last);
  if (last) return after_line(map, last->end_line, last->indent + statement(last->section));
  if (depth == 0) return root_key(map, root, statement(0));
  std::size_t arrays_seen = 0;
  for (const Header& h : headers(map, root)) {
    if (place->array_index) {
      // The n-th [[name]] header of the array (name: the key's parts before the index).
      if (h.array && h.table.size() == depth - 1 && std::equal(h.table.begin(), h.table.end(), key.begin()) &&
          arrays_seen++ == *place->array_index) {
        return after_line(map, h.line, statement(depth));
      }
      continue;
    }
    if (!h.array && h.table.size() == depth && std::equal(h.table.begin(), h.table.end(), key.begin())) {
      return after_line(map, h.line, statement(depth));
    }
  }
  if (place->array_index) {
    why = "the [[" + key_text(key, 0, depth - 1) + "]] table of " + key_text(key, 0, key.size()) +
          " is not written as a header in the file";
    return std::nullopt;
  }
  // Only implied by deeper headers ([a.b] makes a): a header of its own may come later.
  Edit e = new_table(map, key);
  e.insert += statement(key.size() - 1) + map.eol();
  return e;
}

// ---- Notes above keys, and keys turned into comments.

// The lines [first, last] (1-based) of the statement writing `key` on lines of its own
// (`key = value`, the value perhaps spanning lines). nullopt when the key is not in the
// text; `cannot` is set when it is, but not as such a statement (in an inline table's
// braces, or somewhere find_place refuses), where no comment can go.
struct StatementLines {
  std::size_t first = 0, last = 0;
};
std::optional<StatementLines> statement_lines(const TextMap& map, const toml::table& root, const KeyPath& key,
                                              bool& cannot) {
  std::string why;
  const std::optional<Place> place = find_place(root, key, why);
  cannot = !place.has_value();
  if (!place || !place->value) return std::nullopt;
  const toml::source_region& r = place->value->source();
  cannot = true;
  if (place->in_braces || r.begin.line < 1 || r.end.line < r.begin.line || r.end.line > map.lines()) {
    return std::nullopt;
  }
  KeyReader reader(map.text(), map.line_start(r.begin.line));
  reader.skip_space();
  const std::optional<KeyPath> parts = reader.key();
  if (!parts || !reader.take('=') || parts->size() > key.size() ||
      !std::equal(parts->rbegin(), parts->rend(), key.rbegin())) {
    return std::nullopt;
  }
  cannot = false;
  return StatementLines{r.begin.line, r.end.line};
}

// A comment's text on one line: control characters (a newline above all) become spaces.
std::string comment_text(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return out;
}

std::string indent_of(const TextMap& map, std::size_t line) {
  const std::string_view rest = map.text().substr(map.line_start(line));
  return std::string(rest.substr(0, std::min(rest.find_first_not_of(" \t"), rest.size())));
}

// "# " + note on the line above `key`'s statement, or in place of an earlier note there.
void write_note(std::string& text, const KeyPath& key, const std::string& note, const std::string& marker) {
  std::string error;
  const std::optional<toml::table> root = parse_toml(text, error);
  if (!root) return;  // the final check says why
  const TextMap map(text);
  bool cannot = false;
  const std::optional<StatementLines> lines = statement_lines(map, *root, key, cannot);
  if (!lines) return;
  const std::string indent = indent_of(map, lines->first);
  const std::string line = indent + "# " + comment_text(note);
  if (lines->first > 1 && !marker.empty()) {
    const std::size_t above = lines->first - 1;
    const std::size_t start = map.line_start(above);
    std::size_t end = map.line_end(above);
    if (end > start && text[end - 1] == '\r') --end;
    const std::string_view previous = std::string_view(text).substr(start, end - start);
    const std::size_t lead = std::min(previous.find_first_not_of(" \t"), previous.size());
    if (previous.substr(lead).starts_with("# " + comment_text(marker))) {
      text.replace(start, end - start, line);
      return;
    }
  }
  text.insert(map.line_start(lines->first), line + map.eol());
}

// `key`'s statement as comments: "# " before each of its lines, "  # " + note after the
// last. False when the key is in the text but cannot be commented out.
bool comment_out_key(std::string& text, const KeyPath& key, const std::string& note, bool& done) {
  done = false;
  std::string error;
  const std::optional<toml::table> root = parse_toml(text, error);
  if (!root) return true;  // the final check says why
  const TextMap map(text);
  bool cannot = false;
  const std::optional<StatementLines> lines = statement_lines(map, *root, key, cannot);
  if (!lines) return !cannot;
  std::size_t end = map.line_end(lines->last);
  if (end > map.line_start(lines->last) && text[end - 1] == '\r') --end;
  // Every place is found before the text changes: the map reads the text as it was.
  std::vector<std::size_t> marks;  // where each line's "# " goes, last line first
  for (std::size_t line = lines->last; line >= lines->first; --line) {
    marks.push_back(map.line_start(line) + indent_of(map, line).size());
  }
  // From the end backwards, so no insertion moves a place still to come.
  if (!note.empty()) text.insert(end, "  # " + comment_text(note));
  for (const std::size_t at : marks) text.insert(at, "# ");
  done = true;
  return true;
}

void erase_value(toml::table& root, const KeyPath& key) {
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < key.size() && t; ++i) {
    toml::node* next = t->get(key[i]);
    t = next ? next->as_table() : nullptr;
  }
  if (t) t->erase(key.back());
}

// ---- Checking what would be written.

bool same_scalar(const toml::node& a, const toml::node& b) {
  if (const auto* x = a.as_floating_point()) {
    const double p = x->get(), q = b.as_floating_point()->get();
    return p == q || (std::isnan(p) && std::isnan(q));
  }
  if (const auto* x = a.as_integer()) return x->get() == b.as_integer()->get();
  if (const auto* x = a.as_boolean()) return x->get() == b.as_boolean()->get();
  if (const auto* x = a.as_string()) return x->get() == b.as_string()->get();
  if (const auto* x = a.as_date()) return x->get() == b.as_date()->get();
  if (const auto* x = a.as_time()) return x->get() == b.as_time()->get();
  if (const auto* x = a.as_date_time()) return x->get() == b.as_date_time()->get();
  return false;
}

// The first key (dotted, with [i] for array elements) where `a` and `b` differ, if any.
std::optional<std::string> first_difference(const toml::node& a, const toml::node& b, const std::string& at) {
  if (a.type() != b.type()) return at;
  if (const toml::table* ta = a.as_table()) {
    const toml::table& tb = *b.as_table();
    for (auto&& [k, v] : tb) {
      if (!ta->contains(k.str())) return at + (at.empty() ? "" : ".") + key_part_text(k.str());
    }
    for (auto&& [k, v] : *ta) {
      const std::string name = at + (at.empty() ? "" : ".") + key_part_text(k.str());
      const toml::node* w = tb.get(k.str());
      if (!w) return name;
      if (auto d = first_difference(v, *w, name)) return d;
    }
    return std::nullopt;
  }
  if (const toml::array* xa = a.as_array()) {
    const toml::array& xb = *b.as_array();
    if (xa->size() != xb.size()) return at;
    for (std::size_t i = 0; i < xa->size(); ++i) {
      if (auto d = first_difference(*xa->get(i), *xb.get(i), at + "[" + std::to_string(i) + "]")) return d;
    }
    return std::nullopt;
  }
  return same_scalar(a, b) ? std::nullopt : std::optional<std::string>(at);
}

void set_value(toml::table& root, const KeyPath& key, const toml::node& value) {
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < key.size() && t; ++i) {
    if (const auto index = table_array_index(key, i + 1)) {
      toml::array* tables = t->emplace<toml::array>(key[i]).first->second.as_array();
      if (tables == nullptr) return;
      if (*index == tables->size()) tables->push_back(toml::table{});
      t = *index < tables->size() ? tables->get(*index)->as_table() : nullptr;
      ++i;  // past the index's part
      continue;
    }
    t = t->emplace<toml::table>(key[i]).first->second.as_table();
  }
  if (t) value.visit([&](const auto& v) { t->insert_or_assign(key.back(), v); });
}

struct NewValue {
  KeyPath key;
  toml::table holder;  // {v = the value}
};

std::optional<NewValue> read_change(const std::string& name, const std::string& value, std::string& why) {
  NewValue n{split_key(name), {}};
  if (std::any_of(n.key.begin(), n.key.end(), [](const std::string& p) { return p.empty(); })) {
    why = "'" + name + "' is not a dotted key";
    return std::nullopt;
  }
  std::string error;
  std::optional<toml::table> holder;
  if (value.find_first_of("\r\n") == std::string::npos) holder = parse_toml("v = " + value, error);
  if (!holder || holder->size() != 1 || !holder->contains("v")) {
    why = "the new value of " + name + " is not one line of TOML" + (error.empty() ? "" : " (" + error + ")");
    return std::nullopt;
  }
  n.holder = std::move(*holder);
  return n;
}

TextUpdate refused(std::string why) {
  TextUpdate u;
  u.error = util::printable(why);
  return u;
}

// The file's text; "" for a file that does not exist yet.
std::string read_file(const std::string& path, std::string& error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) error = "cannot read " + path + ": " + std::strerror(errno);
    return "";
  }
  if (!S_ISREG(st.st_mode)) {
    error = path + " is not a regular file";
    return "";
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in) error = "cannot read " + path + ": " + std::strerror(errno);
  return s.str();
}

std::string listed(const KeyChanges& changes) {
  std::string out;
  for (const auto& [key, value] : changes) out += (out.empty() ? "" : "; ") + key + " = " + value;
  return out;
}

}  // namespace

TextUpdate update_toml_text(std::string_view text, const KeyChanges& changes) {
  TextEdits edits;
  edits.set = changes;
  return edit_toml_text(text, edits);
}

TextUpdate edit_toml_text(std::string_view text, const TextEdits& edits) {
  const KeyChanges& changes = edits.set;
  std::string error;
  const std::optional<toml::table> original = parse_toml(text, error);
  if (!original) return refused("it is not valid TOML (" + error + ")");
  std::vector<NewValue> values;
  for (const auto& [name, value] : changes) {
    std::optional<NewValue> n = read_change(name, value, error);
    if (!n) return refused(error);
    values.push_back(std::move(*n));
  }
  std::string now(text);
  std::optional<toml::table> reread;  // a copy of a toml::table loses its source regions: parse again
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (i > 0 && !(reread = parse_toml(now, error))) {
      return refused("writing " + changes[i - 1].first + " would leave invalid TOML (" + error + ")");
    }
    const TextMap map(now);
    const std::optional<Edit> edit = plan(map, i == 0 ? *original : *reread, values[i].key, changes[i].second, error);
    if (!edit) return refused(error);
    now.replace(edit->at, edit->erase, edit->insert);
  }
  if (!edits.note.empty()) {
    for (const NewValue& n : values) write_note(now, n.key, edits.note, edits.note_marker);
  }
  TextUpdate u;
  std::vector<KeyPath> gone;
  for (const std::string& name : edits.comment_out) {
    bool done = false;
    const KeyPath key = split_key(name);
    if (!comment_out_key(now, key, edits.comment_out_note, done)) u.left.push_back(name);
    if (done) {
      gone.push_back(key);
      u.commented_out.push_back(name);
    }
  }
  // What is written must read back as the old document with the new values set (and the
  // commented-out ones gone), and nothing else changed.
  const std::optional<toml::table> written = parse_toml(now, error);
  if (!written) return refused("the text written would not be valid TOML (" + error + ")");
  toml::table expected = *original;
  for (const NewValue& n : values) set_value(expected, n.key, *n.holder.get("v"));
  for (const KeyPath& key : gone) erase_value(expected, key);
  if (const auto diff = first_difference(expected, *written, "")) {
    return refused("the text written would not read back as the old values and the new ones (it differs at " +
                   (diff->empty() ? std::string("the top") : *diff) + ")");
  }
  u.ok = true;
  u.text = std::move(now);
  return u;
}

KeyChanges changed_keys(const Config& from, const Config& to) {
  KeyChanges out;
  for (const Key& k : schema()) {
    const std::string a = format_value(k.get(from)), b = format_value(k.get(to));
    if (a != b) out.emplace_back(k.name, b);
  }
  // The [[render.output]] tables' keys (a table missing on one side reads as its defaults).
  for (std::size_t i = 0; i < std::max(from.render.outputs.size(), to.render.outputs.size()); ++i) {
    for (const Key& k : output_keys(i)) {
      const std::string a = format_value(k.get(from)), b = format_value(k.get(to));
      if (a != b) out.emplace_back(k.name, b);
    }
  }
  return out;
}

SaveResult save_config(const std::string& path, const Config& started, const Config& current) {
  return save_keys(path, changed_keys(started, current));
}

SaveResult save_keys(const std::string& path, const KeyChanges& changes) {
  TextEdits edits;
  edits.set = changes;
  return save_edits(path, edits);
}

SaveResult save_edits(const std::string& path, const TextEdits& edits) {
  const KeyChanges& changes = edits.set;
  SaveResult r;
  r.changed = changes.size();
  std::string read_error;
  const std::string text = read_file(path, read_error);
  if (!read_error.empty()) {
    r.error = read_error + ": nothing saved (" + listed(changes) + ")";
    return r;
  }
  const TextUpdate updated = edit_toml_text(text, edits);
  if (!updated.ok) {
    r.error = path + " was left as it is, because " + updated.error + ": nothing saved (" + listed(changes) + ")";
    return r;
  }
  r.left = updated.left;
  r.commented_out = updated.commented_out;
  // A read-only file (write_file refuses it) or one that cannot be written is left alone.
  std::string error;
  if (util::write_file(path, updated.text, error)) {
    r.ok = true;
    r.path = path;
    return r;
  }
  const std::string copy = path + ".saved.toml";
  std::string copy_error;
  if (util::write_file(copy, updated.text, copy_error)) {
    r.ok = true;
    r.path = copy;
    return r;
  }
  r.error = error + "; " + copy_error;
  return r;
}

}  // namespace curtain::config
