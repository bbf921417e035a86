// One OSC message as plain values, for the dialect adapters (osc_decoder*.cpp), and the one
// place that reads an argument as a number. The adapters never touch oscpack, so every
// oscpack exception is caught where the bytes are parsed (OscDecoder::decode). Private to
// curtain_input.
//
// Numbers as sent: each OSC library picks the type tag of a plain number its own way
// (osc.js and osc-min send every number as 'f', node-osc and liblo a whole one as 'i';
// 'd' and 'h' are one option away), so wherever curtain reads a number it takes any of
// i, f, d and h, and T or F where the value is on or off. A form is spelt one letter per
// argument (OscMessageView::fits):
//   s  a string ('s' or 'S')
//   n  a number, read as a float (a non-finite one is the tracker's to count)
//   k  an integer: 'i', an 'h' within int32, or an integral finite 'f' or 'd' within int32
//   u  a 32-bit serial number (TUIO 2.0 frame ids): as k, up to 2^32 - 1 as well
//   b  on or off: 'T', 'F', or a number (0 is off; a NaN is neither)
//   v  a value of any of those kinds (/curtain/set's value: the schema decides)
//   t  an OSC time tag
// The exact forms the bridges send read as before, bit for bit: 'f' is the float sent, 'i'
// the int32 sent, 'd' the double narrowed to float as it always was.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

namespace curtain::input {

struct OscArg {
  char tag = 0;
  std::int32_t i = 0;  // 'i'
  std::int64_t h = 0;  // 'h'
  float f = 0.0f;      // 'f'
  double d = 0.0;      // 'd'
  bool on = false;     // 'T' (true) and 'F' (false)
  std::string_view s;  // 's', 'S'
};

inline bool is_number_tag(char tag) { return tag == 'i' || tag == 'f' || tag == 'd' || tag == 'h'; }
inline bool is_string_tag(char tag) { return tag == 's' || tag == 'S'; }
inline bool is_switch_tag(char tag) { return tag == 'T' || tag == 'F'; }

// The argument as a float: any number; false for anything else.
inline bool read_real(const OscArg& a, float& out) {
  switch (a.tag) {
    case 'f':
      out = a.f;
      return true;
    case 'd':
      out = static_cast<float>(a.d);
      return true;
    case 'i':
      out = static_cast<float>(a.i);
      return true;
    case 'h':
      out = static_cast<float>(a.h);
      return true;
    default:
      return false;
  }
}

// The argument as a whole number within [lo, hi]: an 'i' or 'h' in range, or an integral,
// finite 'f' or 'd' in range. A fraction, an infinity or a NaN is no integer.
inline bool read_integer(const OscArg& a, std::int64_t lo, std::int64_t hi, std::int64_t& out) {
  double real = 0.0;
  switch (a.tag) {
    case 'i':
      out = a.i;
      return out >= lo && out <= hi;
    case 'h':
      out = a.h;
      return out >= lo && out <= hi;
    case 'f':
      real = a.f;
      break;
    case 'd':
      real = a.d;
      break;
    default:
      return false;
  }
  // Compared as doubles before the cast: a double past int64 would make the cast undefined.
  if (!std::isfinite(real) || std::trunc(real) != real) return false;
  if (real < static_cast<double>(lo) || real > static_cast<double>(hi)) return false;
  out = static_cast<std::int64_t>(real);
  return true;
}

inline bool read_int32(const OscArg& a, std::int32_t& out) {
  std::int64_t v = 0;
  if (!read_integer(a, INT32_MIN, INT32_MAX, v)) return false;
  out = static_cast<std::int32_t>(v);
  return true;
}

// A 32-bit serial number: an int32 as its bits (how TUIO 2.0's servers send them), or a
// whole number up to 2^32 - 1.
inline bool read_serial(const OscArg& a, std::uint32_t& out) {
  std::int64_t v = 0;
  if (!read_integer(a, INT32_MIN, UINT32_MAX, v)) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

// On or off: 'T' or 'F', or a number that is not a NaN (0 is off).
inline bool read_switch(const OscArg& a, bool& out) {
  switch (a.tag) {
    case 'T':
    case 'F':
      out = a.on;
      return true;
    case 'i':
      out = a.i != 0;
      return true;
    case 'h':
      out = a.h != 0;
      return true;
    case 'f':
      out = a.f != 0.0f;
      return !std::isnan(a.f);
    case 'd':
      out = a.d != 0.0;
      return !std::isnan(a.d);
    default:
      return false;
  }
}

// Whether `a` is of the kind the form letter names (see the top of this file).
inline bool fits_letter(const OscArg& a, char letter) {
  std::int32_t i = 0;
  std::uint32_t u = 0;
  bool on = false;
  switch (letter) {
    case 's':
      return is_string_tag(a.tag);
    case 'n':
      return is_number_tag(a.tag);
    case 'k':
      return read_int32(a, i);
    case 'u':
      return read_serial(a, u);
    case 'b':
      return read_switch(a, on);
    case 'v':
      return is_string_tag(a.tag) || is_number_tag(a.tag) || is_switch_tag(a.tag);
    case 't':
      return a.tag == 't';
    default:
      return false;
  }
}

struct OscMessageView {
  std::string_view address;
  std::string_view tags;  // without the leading ','
  std::vector<OscArg> args;

  // Exactly one argument per letter of `form`, each of its kind.
  bool fits(std::string_view form) const {
    if (args.size() != form.size()) return false;
    for (std::size_t k = 0; k < form.size(); ++k) {
      if (!fits_letter(args[k], form[k])) return false;
    }
    return true;
  }
  // `prefix`, then any number of arguments of kind `rest` (e.g. "s" then integers).
  bool fits_then(std::string_view prefix, char rest) const {
    if (args.size() < prefix.size() || !fits_prefix(prefix)) return false;
    for (std::size_t k = prefix.size(); k < args.size(); ++k) {
      if (!fits_letter(args[k], rest)) return false;
    }
    return true;
  }
  // The first arguments are of the kinds of `prefix` (more may follow).
  bool fits_prefix(std::string_view prefix) const {
    if (args.size() < prefix.size()) return false;
    for (std::size_t k = 0; k < prefix.size(); ++k) {
      if (!fits_letter(args[k], prefix[k])) return false;
    }
    return true;
  }
  // Reads of an argument the form has checked (0 when it is not of that kind).
  float real(std::size_t k) const {
    float v = 0.0f;
    return read_real(args[k], v) ? v : 0.0f;
  }
  std::int32_t int32(std::size_t k) const {
    std::int32_t v = 0;
    return read_int32(args[k], v) ? v : 0;
  }
  bool on(std::size_t k) const {
    bool v = false;
    return read_switch(args[k], v) && v;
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
