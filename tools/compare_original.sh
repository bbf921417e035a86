#!/usr/bin/env bash
# curtain against the original algorithm (bench/original_curtain.cpp) on the same schedule:
# for each grid and K, RUNS runs of each, interleaved, and the medians of ns per
# link-iteration with their ratio. Usage: tools/compare_original.sh [RUNS]  (default 3)
# Needs the Release build (tools/test or cmake --build --preset release).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
bin=build/bin
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "| grid | K | original (ns/link-iter) | curtain (ns/link-iter) | original / curtain |"
echo "|---|---|---|---|---|"
for grid in 80x56 256x256 512x512; do
  for k in 3 10; do
    o=() c=()
    for ((i = 0; i < runs; i++)); do
      o+=("$("$bin/curtain_original_bench" --grid "$grid" --iterations "$k" 2>/dev/null | cut -d, -f7)")
      c+=("$("$bin/curtain" bench --grid "$grid" --iterations "$k" 2>/dev/null | cut -d, -f7)")
    done
    mo=$(printf '%s\n' "${o[@]}" | median)
    mc=$(printf '%s\n' "${c[@]}" | median)
    echo "| $grid | $k | $mo | $mc | $(awk -v a="$mo" -v b="$mc" 'BEGIN {printf "%.1f×", a / b}') |"
  done
done
