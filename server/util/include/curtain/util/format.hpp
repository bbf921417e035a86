// printf into a std::string, for log lines and reports. The attribute keeps the compiler
// checking every format against its arguments.
#pragma once

#include <string>

namespace curtain::util {

[[gnu::format(printf, 1, 2)]] std::string format_text(const char* pattern, ...);

}  // namespace curtain::util
