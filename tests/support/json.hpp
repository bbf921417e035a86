// A small JSON reader for tests (state files, status replies). Throws on bad input.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace curtain::testing {

class Json {
 public:
  enum class Type { null, boolean, number, string, array, object };
  static Json parse(std::string_view text);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::null; }
  bool boolean() const;
  double number() const;
  const std::string& string() const;
  const std::vector<Json>& array() const;
  bool has(const std::string& key) const;
  // Object member; a dotted path ("osc.malformed") walks nested objects.
  const Json& operator[](const std::string& path) const;
  const Json& operator[](std::size_t index) const { return array().at(index); }

 private:
  Type type_ = Type::null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  std::vector<Json> array_;
  std::map<std::string, Json> object_;
  friend class JsonParser;
};

}  // namespace curtain::testing
