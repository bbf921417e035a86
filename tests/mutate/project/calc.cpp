// The end-to-end fixture's library: tools/mutate --generate mutates it, check.cpp is its
// suite (tests/mutate/mutate_test.py says which mutant gets which fate, and why).
#include "calc.hpp"

int clamp_low(int v, int lo) {
  if (v < lo) return lo;
  return v;
}

int twice(int v) { return v * 2; }

int lookup(const int* table, int i) { return table[i]; }

int third(const int* table) { return lookup(table, 2); }

void drain(int& n) {
  while (n > 0) --n;
}
