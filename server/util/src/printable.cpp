#include "curtain/util/printable.hpp"

namespace curtain::util {

namespace {

char hex_digit(unsigned value) { return "0123456789abcdef"[value & 0xf]; }

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (u >= 0x20 && u < 0x7f) {
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (ch == '\r') {
      out += "\\r";
    } else {
      out += "\\x";
      out += hex_digit(u >> 4);
      out += hex_digit(u);
    }
  }
  return out;
}

}  // namespace curtain::util
