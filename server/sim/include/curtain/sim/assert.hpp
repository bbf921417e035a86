// The sim's invariant checks: what the step relies on and what it promises, stated in the
// code (docs/architecture.md, "Invariants").
//
//   CURTAIN_ASSERT(condition, "message")  a cheap condition at the point it must hold
//   CURTAIN_VALIDATE(checker(...))        a whole-structure check: the checker returns
//                                         what is wrong (std::string), empty when nothing
//
// Both are on when the build defines CURTAIN_SIM_ASSERTS=1 (the CMake option of that name:
// on by default in Debug and the sanitizer builds) and compiled out to nothing otherwise,
// so a Release build runs exactly the code it would without them. Compiled out, the
// operands are not evaluated (sizeof), but they still have to compile, so a check cannot
// rot in the build that skips it. A failed check prints file:line, the check and the
// message to stderr and aborts: no exception, no handler, nothing to configure.
#pragma once

#include <string>
#include <string_view>

#ifndef CURTAIN_SIM_ASSERTS
#define CURTAIN_SIM_ASSERTS 0
#endif

namespace curtain::sim {

// Whether this translation unit was compiled with the checks; asserts_compiled_in()
// (assert.cpp) says the same of the library itself.
inline constexpr bool kAssertsEnabled = CURTAIN_SIM_ASSERTS != 0;
bool asserts_compiled_in();

namespace detail {
// Prints "file:line: sim invariant failed: check: message" to stderr and aborts.
[[noreturn]] void invariant_failed(const char* file, int line, const char* check, std::string_view message) noexcept;
}  // namespace detail

}  // namespace curtain::sim

#if CURTAIN_SIM_ASSERTS
#define CURTAIN_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)      \
               : ::curtain::sim::detail::invariant_failed(__FILE__, __LINE__, #condition, message))
#define CURTAIN_VALIDATE(checker)                                                               \
  do {                                                                                          \
    if (const std::string curtain_problem_ = (checker); !curtain_problem_.empty()) {            \
      ::curtain::sim::detail::invariant_failed(__FILE__, __LINE__, #checker, curtain_problem_); \
    }                                                                                           \
  } while (false)
#else
#define CURTAIN_ASSERT(condition, message) static_cast<void>(sizeof(static_cast<bool>(condition)) + sizeof(message))
#define CURTAIN_VALIDATE(checker) static_cast<void>(sizeof(checker))
#endif
