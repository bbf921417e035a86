#!/usr/bin/env bash
# Disassembles the sim library and fails on any instruction that would make a state hash
# depend on the CPU: a fused multiply-add (the build passes -ffp-contract=off and the
# kernels call no MulAdd) or an approximate reciprocal or square root. It also checks
# that the vector kernels are there at all (a vector square root per target), and that
# the x86-64 baseline ("sse2", Highway's SSSE3 target) holds no instruction newer than
# SSE2, so every x86-64 CPU runs it (server/sim/src/kernels.cpp), and that no AES or
# carry-less multiply is used (the CPU check does not ask for them: server/sim/src/simd.cpp).
# Usage: check_instructions.sh OBJDUMP LIBRARY ARCH   (ARCH: x86_64 or aarch64)
set -euo pipefail
objdump=$1 library=$2 arch=$3
listing=$(mktemp)
trap 'rm -f "$listing"' EXIT
"$objdump" -d --no-show-raw-insn -C "$library" > "$listing"
fail=0
forbid() {  # forbid NAME REGEX [SCOPE-REGEX]: no instruction matching REGEX (inside functions matching SCOPE)
  local name=$1 regex=$2 scope=${3:-.}
  local hits
  hits=$(awk -v scope="$scope" '/^[0-9a-f]+ <.*>:$/ { on = ($0 ~ scope); fn = $0 } on && /^ +[0-9a-f]+:/ { print fn " " $0 }' "$listing" |
         grep -E "$regex" || true)
  if [[ -n "$hits" ]]; then
    echo "FAIL: $name in $library:" >&2
    echo "$hits" | head -20 >&2
    fail=1
  fi
}
require() {  # require NAME REGEX: at least one instruction matching REGEX
  if ! grep -qE "$2" "$listing"; then
    echo "FAIL: no $1 in $library" >&2
    fail=1
  fi
}
case "$arch" in
  x86_64)
    forbid "fused multiply-add" '\s(v?f(n?m)(add|sub)[0-9a-z]*)\s'
    forbid "approximate reciprocal or square root" '\s(v?rcp(ps|ss|14ps|14ss|28ps)|v?rsqrt(ps|ss|14ps|14ss|28ps))\s'
    forbid "AES or carry-less multiply" '\s(v?aes[a-z]*|v?pclmul[a-z]*)\s'
    require "AVX-512 square root" 'vsqrtps\s.*%zmm'
    require "AVX2 square root" 'vsqrtps\s.*%ymm'
    require "SSE square root" '\ssqrtps\s'
    # SSSE3, SSE4.1/4.2, AVX and later mnemonics in the baseline target's functions.
    forbid "an instruction newer than SSE2 in the sse2 target" \
      '\s(pshufb|palignr|pabs[bwd]|ph(add|sub)s?[wd]|pmaddubsw|pmulhrsw|psign[bwd]|blendv?p[sd]|pblend[vw]|pblendvb|roundp[sd]|rounds[sd]|dpp[sd]|insertps|extractps|pextr[bdq]|pinsr[bdq]|pmin[su][bdw]|pmax[su][bdw]|pmovsx|pmovzx|pmuldq|pmulld|pcmpeqq|pcmpgtq|packusdw|ptest|popcnt|crc32|lzcnt|tzcnt|v[a-z0-9]+)\s' \
      'N_SSSE3::'
    ;;
  aarch64)
    forbid "fused multiply-add" '\s(fmla|fmls|fmad|fmsb|fnmla|fnmls|fnmad|fnmsb|fmadd|fmsub|fnmadd|fnmsub)\s'
    forbid "approximate reciprocal or square root" '\s(frecpe|frecps|frsqrte|frsqrts)\s'
    forbid "AES or polynomial multiply" '\s(aese|aesd|aesmc|aesimc|pmull2?)\s'
    require "NEON square root" 'fsqrt\s+v[0-9]+\.4s'
    require "SVE square root" 'fsqrt\s+z[0-9]+\.s'
    ;;
  *)
    echo "check_instructions.sh: unknown architecture $arch" >&2
    exit 2
    ;;
esac
if (( fail )); then exit 1; fi
echo "$library: no fused multiply-add, no approximation; vector kernels present"
