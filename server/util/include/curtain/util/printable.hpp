// Text from outside (OSC addresses and names, file names, config values) made safe to
// print: one line of printable ASCII, whatever its bytes.
#pragma once

#include <string>
#include <string_view>

namespace curtain::util {

// `text` as printable ASCII: \n, \t, \r, and every other byte outside 0x20..0x7e
// (controls, DEL, UTF-8) as \xNN. The log writes every line through it.
std::string printable(std::string_view text);

}  // namespace curtain::util
