// The schema: every config key with its type, unit, range, default and a one-line
// description. It is the single source for validation, --set, `config --print-defaults`
// and the docs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "curtain/config/config.hpp"

namespace curtain::config {

// One element of a tuple (Kind::tuple_list): an integer, a number or a word.
using Scalar = std::variant<std::int64_t, double, std::string>;
using Tuple = std::vector<Scalar>;

using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<std::string>, std::vector<std::int64_t>,
                           std::vector<double>, std::vector<Tuple>>;

// tuple_list: a list of short arrays whose positions have kinds of their own, e.g.
// sim.ladder = [[15, 3], [30, 1, "approximate"]] (Key::fields says what each position is).
enum class Kind { boolean, integer, number, string, choice, string_list, integer_list, number_list, tuple_list };

// One position of a tuple_list's entries: its name in messages ("h"), its kind (integer,
// number or choice), unit, inclusive range and choices, as for a key of that kind.
struct TupleField {
  std::string name;
  Kind kind = Kind::number;
  std::string unit;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;
};

struct Key {
  std::string name;  // dotted, e.g. "cloth.columns"
  Kind kind = Kind::number;
  std::string unit;  // "px", "ms", "s", "" ...
  std::string help;  // one line
  // Inclusive range of numbers, integers and the elements of integer and number lists.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;        // (min, max] instead of [min, max]
  std::vector<std::string> choices;  // for Kind::choice
  // For Kind::integer: one string the key also takes besides its range (sim.threads'
  // "auto"); "" for none.
  std::string word;
  // For Kind::tuple_list: what each position of an entry is; the first `required_fields`
  // must be given, the rest may be left out. At most `max_entries` entries.
  std::vector<TupleField> fields;
  std::size_t required_fields = 0;
  std::size_t max_entries = 0;
  // For Kind::integer: any string is taken too (a [[render.output]]'s display: an index or a name).
  bool any_word = false;
  // For Kind::number_list: one number is taken as a list of one (and the range is shown).
  bool one_or_list = false;
  bool rebuilds_cloth = false;  // a change rebuilds the cloth
  std::function<Value(const Config&)> get;
  std::function<void(Config&, const Value&)> set;  // the value is already validated
  // Further validation of a value of the right kind; returns "" or the problem.
  std::function<std::string(const Value&)> check;
};

const std::vector<Key>& schema();
// The keys of one [custom.<name>] table (a bridge declared in the config), named
// "custom.<name>.<leaf>", on the entry of config.input.custom with that name (added when
// a key is set). They are not in schema(): their names come from the config.
std::vector<Key> custom_mapping_keys(const std::string& name);
// The keys of the [[render.output]] table `index` (from 0): "render.output.<index>.<leaf>",
// on config.render.outputs[index] (added, with any before it, when a key is set; read
// as the defaults while missing). --set takes them by that name; in a file they are the
// keys of the index-th [[render.output]] table.
std::vector<Key> output_keys(std::size_t index);
// The index in "render.output.<index>..." (no leading zeros, below 100), or nothing.
std::optional<std::size_t> output_index(std::string_view name);
// Letters, digits, '_' and '-', 1 to 32 of them.
bool valid_custom_name(std::string_view name);
// The <name> in "custom.<name>.<leaf>" when it is a valid name, or nothing (the leaf is
// not checked). The view points into `key`.
std::optional<std::string_view> custom_mapping_name(std::string_view key);
const Key* find_key(std::string_view name);
// The closest known key, or "" when nothing is close.
std::string suggest_key(std::string_view unknown);
// True when `name` is a table in the schema (e.g. "cloth" or "mapping.tuio").
bool is_section(std::string_view name);

// Checks a value's kind (coercing integer to number) and range. Returns "" or the problem.
std::string validate_value(const Key& key, Value& value);
// One entry of a tuple_list key: its length and each element's kind (coercing integer to
// number) and range. Returns "" or the problem, naming the element ("K: ...").
std::string validate_tuple(const Key& key, Tuple& entry);
// The value as TOML text.
std::string format_value(const Value& value);
// "integer, 2..4096", "one of top, bottom, ...", etc.
std::string describe(const Key& key);

// Echoing user text in messages. Every message is one line of printable ASCII however
// odd the input: other bytes are escaped, and a name or value longer than kEchoLimit
// bytes is cut, with its length given.
inline constexpr std::size_t kEchoLimit = 80;
// `text` between `open` and `close`, printable and cut: "'cloth.colums'", or
// "'aaaa...' (1048576 bytes)".
std::string echo(std::string_view text, char open = '\'', char close = '\'');
// format_value for a message: strings cut like echo() ("\"aaaa...\" (1048576 bytes)"),
// long lists cut after kEchoLimit bytes ("[1, 2, ...] (5000 items)").
std::string shown_value(const Value& value);

}  // namespace curtain::config
