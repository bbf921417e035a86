// The fixture project's suite: exits 1 on the first wrong answer. It checks twice() only
// at 2, where v * 2 and v + 2 agree, so that mutant survives.
#include <cstdio>

#include "calc.hpp"

static int failures = 0;

static void expect(bool ok, const char* what) {
  if (!ok) {
    std::printf("FAILED: %s\n", what);
    ++failures;
  }
}

int main() {
  expect(clamp_low(1, 3) == 3, "clamp_low(1, 3) == 3");
  expect(clamp_low(5, 3) == 5, "clamp_low(5, 3) == 5");
  expect(twice(2) == 4, "twice(2) == 4");
  const int table[] = {10, 20, 30, 40};
  expect(third(table) == 30, "third(table) == 30");
  int n = 3;
  drain(n);
  expect(n == 0, "drain(3) leaves 0");
  return failures == 0 ? 0 : 1;
}
