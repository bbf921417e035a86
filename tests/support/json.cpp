#include "tests/support/json.hpp"

#include <cstdlib>

namespace curtain::testing {

class JsonParser {
 public:
  explicit JsonParser(std::string_view t) : t_(t) {}
  Json value() {
    ws();
    if (i_ >= t_.size()) fail("unexpected end");
    const char c = t_[i_];
    Json j;
    if (c == '{') {
      j.type_ = Json::Type::object;
      ++i_;
      ws();
      if (peek('}')) return ++i_, j;
      for (;;) {
        ws();
        std::string k = str();
        ws();
        expect(':');
        j.object_[k] = value();
        ws();
        if (peek(',')) {
          ++i_;
          continue;
        }
        expect('}');
        return j;
      }
    }
    if (c == '[') {
      j.type_ = Json::Type::array;
      ++i_;
      ws();
      if (peek(']')) return ++i_, j;
      for (;;) {
        j.array_.push_back(value());
        ws();
        if (peek(',')) {
          ++i_;
          continue;
        }
        expect(']');
        return j;
      }
    }
    if (c == '"') {
      j.type_ = Json::Type::string;
      j.string_ = str();
      return j;
    }
    if (t_.substr(i_, 4) == "true") {
      i_ += 4;
      j.type_ = Json::Type::boolean;
      j.bool_ = true;
      return j;
    }
    if (t_.substr(i_, 5) == "false") {
      i_ += 5;
      j.type_ = Json::Type::boolean;
      return j;
    }
    if (t_.substr(i_, 4) == "null") {
      i_ += 4;
      return j;
    }
    const std::string rest(t_.substr(i_));
    char* end = nullptr;
    j.number_ = std::strtod(rest.c_str(), &end);
    if (end == rest.c_str()) fail("bad value");
    i_ += static_cast<std::size_t>(end - rest.c_str());
    j.type_ = Json::Type::number;
    return j;
  }
  void finish() {
    ws();
    if (i_ != t_.size()) fail("trailing characters");
  }

 private:
  [[noreturn]] void fail(const char* what) {
    throw std::runtime_error(std::string("json: ") + what + " at " + std::to_string(i_));
  }
  void ws() {
    while (i_ < t_.size() && (t_[i_] == ' ' || t_[i_] == '\n' || t_[i_] == '\t' || t_[i_] == '\r')) ++i_;
  }
  bool peek(char c) const { return i_ < t_.size() && t_[i_] == c; }
  void expect(char c) {
    if (!peek(c)) fail("unexpected character");
    ++i_;
  }
  std::string str() {
    expect('"');
    std::string out;
    while (i_ < t_.size() && t_[i_] != '"') {
      if (t_[i_] == '\\') {
        ++i_;
        if (i_ >= t_.size()) fail("bad escape");
        const char e = t_[i_];
        if (e == 'n')
          out += '\n';
        else if (e == 't')
          out += '\t';
        else if (e == 'u') {
          out += '?';
          i_ += 4;
        } else
          out += e;
        ++i_;
      } else {
        out += t_[i_++];
      }
    }
    expect('"');
    return out;
  }
  std::string_view t_;
  std::size_t i_ = 0;
};

Json Json::parse(std::string_view text) {
  JsonParser p(text);
  Json j = p.value();
  p.finish();
  return j;
}

bool Json::boolean() const {
  if (type_ != Type::boolean) throw std::runtime_error("json: not a boolean");
  return bool_;
}
double Json::number() const {
  if (type_ != Type::number) throw std::runtime_error("json: not a number");
  return number_;
}
const std::string& Json::string() const {
  if (type_ != Type::string) throw std::runtime_error("json: not a string");
  return string_;
}
const std::vector<Json>& Json::array() const {
  if (type_ != Type::array) throw std::runtime_error("json: not an array");
  return array_;
}
bool Json::has(const std::string& key) const { return type_ == Type::object && object_.count(key) > 0; }
const Json& Json::operator[](const std::string& path) const {
  const auto dot = path.find('.');
  const std::string head = path.substr(0, dot);
  if (type_ != Type::object) throw std::runtime_error("json: not an object looking up " + path);
  auto it = object_.find(head);
  if (it == object_.end()) throw std::runtime_error("json: no key " + head);
  return dot == std::string::npos ? it->second : it->second[path.substr(dot + 1)];
}

}  // namespace curtain::testing
