// The drawing half's fixture (tests/mutate/mutate_test.py): `tools/mutate --generate
// --files tests/mutate/sites.cpp --list` must print exactly sites.expected. The comments
// say which sites each line has; an operator in a comment is none: a < b, x + 1, !ok.
#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#define TWICE(x) ((x) + (x))  // a preprocessor line: none

namespace fixture {

struct Range {
  int lo = 0;   // constant
  int hi = 10;  // constant
  // relational twice, logical; the final return is not deleted
  bool contains(int v) const { return lo <= v && v < hi; }
};

static_assert(sizeof(int) >= 4, "none in a static_assert");

int combine(int a, int b);

/* A block comment with operators: none. if (a > b) return a - b; */
int clamp_sum(const std::vector<int>& values, const Range& r) {
  std::map<int, std::vector<float>> unused;  // template brackets and >>: none
  int sum = 0;                               // a declaration (not deleted); its constant
  for (int v : values) {
    if (!r.contains(v)) continue;  // ! removed; the continue deleted
    sum += v * 2;                  // compound and binary arithmetic, constant, deletion
  }
  const char* text = R"(a < b && c)";  // a raw string: none
  char quote = '<';                    // a character: none
  std::printf("sum %d of %d\n", sum + 1, 3);  // a log line: none, and not deleted
  if (sum > r.hi) return r.hi;                 // relational, condition, early return
  sum = combine(sum, static_cast<int>(quote)) - std::max(sum, 1);  // swap (not max), arithmetic, constant
  const int* first = &sum;             // a pointer declarator: none
  return text[0] == *first ? -1 : 0;   // relational, constants
}

bool ready(bool armed) {
  while (!armed) armed = true;  // condition starts with !, so only ! removed; deletion; true
  return armed || false;        // logical, false
}

#if defined(FIXTURE_EXTRA)
int extra(int a) { return a + 1; }  // under #if: none
#endif

}  // namespace fixture
