// One OSC message as plain values, for the dialect adapters (osc_input*.cpp). The
// adapters never touch oscpack, so every oscpack exception is caught where the bytes are
// parsed (OscDecoder::decode). Private to curtain_input.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace curtain::input {

struct OscArg {
  char tag = 0;
  std::int32_t i = 0;
  float f = 0.0f;  // 'f', and 'd' narrowed to float
  std::string_view s;
  // The argument as a coordinate: 'f', 'd' or 'i'; false for anything else.
  bool number(float& out) const {
    if (tag == 'f' || tag == 'd') {
      out = f;
      return true;
    }
    if (tag == 'i') {
      out = static_cast<float>(i);
      return true;
    }
    return false;
  }
};

struct OscMessageView {
  std::string_view address;
  std::string_view tags;  // without the leading ','
  std::vector<OscArg> args;

  bool has_tags(std::string_view expected) const { return tags == expected; }
  // Tags are `prefix` followed only by `rest` (e.g. "s" then any number of 'i').
  bool tags_are(std::string_view prefix, char rest) const {
    if (!tags.starts_with(prefix)) return false;
    return tags.find_first_not_of(rest, prefix.size()) == std::string_view::npos;
  }
};

// Address helper shared by the adapters.
// A non-empty run of decimal digits.
inline bool all_digits(std::string_view s) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

}  // namespace curtain::input
