#include "tests/fuzz/strict_json.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <utility>

namespace curtain::fuzz {

namespace {

constexpr int kMaxDepth = 64;  // monitor's lines nest two deep; bounds the recursion

class StrictParser {
 public:
  explicit StrictParser(std::string_view text) : text_(text) {}

  bool document(StrictJson& out) {
    whitespace();
    if (!value(out, 0)) return false;
    whitespace();
    if (at_ < text_.size()) return fail("text after the value");
    return true;
  }
  const std::string& error() const { return error_; }

 private:
  bool fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at byte " + std::to_string(at_);
    return false;
  }
  bool more() const { return at_ < text_.size(); }
  char peek() const { return text_[at_]; }
  // JSON's four whitespace characters only (no \f, \v or other bytes).
  void whitespace() {
    while (more() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r')) ++at_;
  }
  bool literal(std::string_view word) {
    if (text_.substr(at_, word.size()) != word) return fail("an invalid value");
    at_ += word.size();
    return true;
  }

  bool value(StrictJson& out, int depth) {
    if (depth > kMaxDepth) return fail("nesting deeper than " + std::to_string(kMaxDepth));
    if (!more()) return fail("the end where a value should be");
    switch (peek()) {
      case '{':
        return object(out, depth);
      case '[':
        return array(out, depth);
      case '"':
        out.type = StrictJson::Type::string;
        return string(out.text);
      case 't':
        out.type = StrictJson::Type::boolean;
        out.boolean = true;
        return literal("true");
      case 'f':
        out.type = StrictJson::Type::boolean;
        out.boolean = false;
        return literal("false");
      case 'n':
        out.type = StrictJson::Type::null;
        return literal("null");
      default:
        out.type = StrictJson::Type::number;
        return number(out.number);
    }
  }

  bool object(StrictJson& out, int depth) {
    out.type = StrictJson::Type::object;
    ++at_;  // '{'
    whitespace();
    if (more() && peek() == '}') return ++at_, true;
    for (;;) {
      whitespace();
      if (!more() || peek() != '"') return fail("a key that is not a string");
      std::string key;
      if (!string(key)) return false;
      if (out.member(key)) return fail("the key \"" + key + "\" twice");
      whitespace();
      if (!more() || peek() != ':') return fail("no ':' after a key");
      ++at_;
      whitespace();
      StrictJson member;
      if (!value(member, depth + 1)) return false;
      out.keys.push_back(std::move(key));
      out.items.push_back(std::move(member));
      whitespace();
      if (more() && peek() == ',') {
        ++at_;
        continue;
      }
      if (more() && peek() == '}') return ++at_, true;
      return fail("neither ',' nor '}' after a member");
    }
  }

  bool array(StrictJson& out, int depth) {
    out.type = StrictJson::Type::array;
    ++at_;  // '['
    whitespace();
    if (more() && peek() == ']') return ++at_, true;
    for (;;) {
      whitespace();
      StrictJson item;
      if (!value(item, depth + 1)) return false;
      out.items.push_back(std::move(item));
      whitespace();
      if (more() && peek() == ',') {
        ++at_;
        continue;
      }
      if (more() && peek() == ']') return ++at_, true;
      return fail("neither ',' nor ']' after an item");
    }
  }

  // -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?, and finite as a double.
  bool number(double& out) {
    const std::size_t start = at_;
    auto digits = [&] {
      const std::size_t first = at_;
      while (more() && peek() >= '0' && peek() <= '9') ++at_;
      return at_ - first;
    };
    if (more() && peek() == '-') ++at_;
    if (!more()) return fail("a '-' without digits");
    if (peek() == '0') {
      ++at_;
      if (more() && peek() >= '0' && peek() <= '9') return fail("a number with a leading zero");
    } else if (digits() == 0) {
      return fail("an invalid value");  // NaN, Infinity, '+', '.5' and any other byte land here
    }
    if (more() && peek() == '.') {
      ++at_;
      if (digits() == 0) return fail("a '.' without digits after it");
    }
    if (more() && (peek() == 'e' || peek() == 'E')) {
      ++at_;
      if (more() && (peek() == '+' || peek() == '-')) ++at_;
      if (digits() == 0) return fail("an exponent without digits");
    }
    const std::string token(text_.substr(start, at_ - start));
    out = std::strtod(token.c_str(), nullptr);
    if (!std::isfinite(out)) return fail("a number beyond a double's range: " + token);
    return true;
  }

  bool hex4(std::uint32_t& out) {
    if (at_ + 4 > text_.size()) return fail("a \\u escape without four hex digits");
    out = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text_[at_++];
      const int v = c >= '0' && c <= '9'   ? c - '0'
                    : c >= 'a' && c <= 'f' ? c - 'a' + 10
                    : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                           : -1;
      if (v < 0) return fail("a \\u escape without four hex digits");
      out = out * 16 + static_cast<std::uint32_t>(v);
    }
    return true;
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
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

  // One UTF-8 sequence starting at a byte >= 0x80: no overlong form, no surrogate, at
  // most U+10FFFF.
  bool utf8_sequence(std::string& out) {
    const auto lead = static_cast<unsigned char>(peek());
    const int length = lead >= 0xc2 && lead <= 0xdf   ? 2
                       : lead >= 0xe0 && lead <= 0xef ? 3
                       : lead >= 0xf0 && lead <= 0xf4 ? 4
                                                      : 0;
    if (length == 0 || at_ + static_cast<std::size_t>(length) > text_.size()) return fail("invalid UTF-8");
    std::uint32_t cp = lead & (0x7f >> length);
    for (int k = 1; k < length; ++k) {
      const auto c = static_cast<unsigned char>(text_[at_ + static_cast<std::size_t>(k)]);
      if ((c & 0xc0) != 0x80) return fail("invalid UTF-8");
      cp = (cp << 6) | (c & 0x3f);
    }
    const std::uint32_t smallest = length == 2 ? 0x80 : length == 3 ? 0x800 : 0x10000;
    if (cp < smallest || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return fail("invalid UTF-8");
    out.append(text_.substr(at_, static_cast<std::size_t>(length)));
    at_ += static_cast<std::size_t>(length);
    return true;
  }

  bool string(std::string& out) {
    ++at_;  // '"'
    for (;;) {
      if (!more()) return fail("an unterminated string");
      const auto c = static_cast<unsigned char>(peek());
      if (c == '"') return ++at_, true;
      if (c < 0x20) return fail("a raw control byte in a string");
      if (c >= 0x80) {
        if (!utf8_sequence(out)) return false;
        continue;
      }
      ++at_;
      if (c != '\\') {
        out += static_cast<char>(c);
        continue;
      }
      if (!more()) return fail("an unterminated string");
      const char e = text_[at_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xdc00 && cp <= 0xdfff) return fail("a lone low surrogate");
          if (cp >= 0xd800 && cp <= 0xdbff) {
            std::uint32_t low = 0;
            if (text_.substr(at_, 2) != "\\u") return fail("a high surrogate without its low half");
            at_ += 2;
            if (!hex4(low)) return false;
            if (low < 0xdc00 || low > 0xdfff) return fail("a high surrogate without its low half");
            cp = 0x10000 + ((cp - 0xd800) << 10) + (low - 0xdc00);
          }
          append_utf8(out, cp);
          break;
        }
        default:
          --at_;
          return fail(std::string("the invalid escape \\") + e);
      }
    }
  }

  std::string_view text_;
  std::size_t at_ = 0;
  std::string error_;
};

}  // namespace

const StrictJson* StrictJson::member(std::string_view key) const {
  if (type != Type::object) return nullptr;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &items[i];
  }
  return nullptr;
}

std::optional<StrictJson> parse_strict_json(std::string_view text, std::string& error) {
  StrictParser parser(text);
  StrictJson out;
  if (!parser.document(out)) {
    error = parser.error();
    return std::nullopt;
  }
  return out;
}

}  // namespace curtain::fuzz
