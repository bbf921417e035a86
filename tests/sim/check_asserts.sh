#!/usr/bin/env bash
# The sim's invariant checks (server/sim/include/curtain/sim/assert.hpp) are in the
# library exactly when the build asked for them. Off, no object but assert.cpp's, which
# defines it, refers to the failure function: every check compiled to nothing. On, the
# cloth, the step, the kernels (every target and the scalar reference) and the simulation
# all do.
# Usage: check_asserts.sh NM LIBRARY on|off
set -euo pipefail
nm=$1 library=$2 expected=$3
users=$("$nm" -A -C --undefined-only "$library" | grep 'curtain::sim::detail::invariant_failed' |
        sed -E 's/^[^:]*:([^:]+):.*/\1/' | sort -u | tr '\n' ' ' || true)
echo "objects calling invariant_failed: ${users:-none}"
if [[ $expected == off ]]; then
  [[ -z $users ]] || { echo "FAIL: checks left in a build without them: $users" >&2; exit 1; }
else
  for object in cloth.cpp.o step.cpp.o kernels.cpp.o kernels_scalar.cpp.o simulation.cpp.o; do
    [[ " $users " == *" $object "* ]] || { echo "FAIL: $object has no checks in a build with them" >&2; exit 1; }
  done
fi
