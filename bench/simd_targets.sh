#!/usr/bin/env bash
# Every vector target this CPU runs, side by side with the original algorithm: for each
# target, ns per link-iteration of `curtain bench --simd TARGET` (one thread) against
# bench/original_curtain.cpp at 80x56, 256x256 and 512x512, K = 3 and 10, RUNS runs of
# each, all targets and the original interleaved, medians; then each stage's cost per
# element (curtain_bench, medians of RUNS repetitions) with its ratio to the best
# target's. Prints the CPU and the load average first: a loaded host's figures are only
# comparable with each other.
# Usage: bench/simd_targets.sh [RUNS]  (default 5). Needs the Release build (build/bin).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
bin=build/bin
for b in curtain curtain_bench curtain_original_bench; do
  [[ -x "$bin/$b" ]] || { echo "simd_targets.sh: $bin/$b is missing: cmake --build --preset release" >&2; exit 2; }
done
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

mapfile -t targets < <("$bin/curtain" bench --list-simd)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || uname -m)
echo "CPU: $cpu, $(nproc) hardware threads; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "targets this CPU runs, best first: ${targets[*]}"
echo

grids=(80x56 256x256 512x512)
ks=(3 10)
declare -A original curtain
for ((i = 0; i < runs; i++)); do
  for grid in "${grids[@]}"; do
    for k in "${ks[@]}"; do
      original[$grid,$k]+="$("$bin/curtain_original_bench" --grid "$grid" --iterations "$k" 2>/dev/null | cut -d, -f7) "
      for t in "${targets[@]}"; do
        curtain[$t,$grid,$k]+="$("$bin/curtain" bench --simd "$t" --grid "$grid" --iterations "$k" 2>/dev/null | cut -d, -f7) "
      done
    done
  done
done

stages_json=$(mktemp)
trap 'rm -f "$stages_json"' EXIT
"$bin/curtain_bench" --benchmark_filter='^Stage(Integrate|RelaxPass|RelaxPassWithTearTest|Bounds|PointerInfluence)/' \
  --benchmark_repetitions="$runs" --benchmark_format=json \
  > "$stages_json" 2>/dev/null

for t in "${targets[@]}"; do
  echo "### $t"
  echo
  echo "| grid | K | original (ns/link-iter) | curtain $t (ns/link-iter) | original / curtain |"
  echo "|---|---|---|---|---|"
  for grid in "${grids[@]}"; do
    for k in "${ks[@]}"; do
      mo=$(tr ' ' '\n' <<< "${original[$grid,$k]}" | grep . | median)
      mc=$(tr ' ' '\n' <<< "${curtain[$t,$grid,$k]}" | grep . | median)
      echo "| ${grid/x/×} | $k | $mo | $mc | $(awk -v a="$mo" -v b="$mc" 'BEGIN {printf "%.1f×", a / b}') |"
    done
  done
  echo
  python3 - "$stages_json" "$t" "${targets[0]}" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))
target, best = sys.argv[2], sys.argv[3]
stages = [("StageIntegrate", "integrate", "particle"), ("StageRelaxPass", "one relaxation pass", "link"),
          ("StageRelaxPassWithTearTest", "first pass, with the tear test", "link"),
          ("StageBounds", "bounds", "particle"), ("StagePointerInfluence", "one pointer", "particle")]
grids = ["81/57", "256/256", "512/512"]
runs = {}
for b in data["benchmarks"]:
    if b.get("run_type") != "iteration":
        continue
    stage, t, w, h = b["run_name"].split("/")
    counter = b.get("ns_per_link", b.get("ns_per_particle"))  # seconds per element
    runs.setdefault((stage, t, w + "/" + h), []).append(counter * 1e9)
cost = {key: sorted(v)[len(v) // 2] for key, v in runs.items()}
print(f"| stage (ns per element, median of repetitions) | 81×57 | 256×256 | 512×512 | {target} / {best} at 256×256 |")
print("|---|---|---|---|---|")
for stage, name, unit in stages:
    cells = [f"{cost[(stage, target, g)]:.3f}" for g in grids]
    ratio = cost[(stage, target, "256/256")] / cost[(stage, best, "256/256")]
    print(f"| {name} (per {unit}) | " + " | ".join(cells) + f" | {ratio:.2f}× |")
print()
EOF
done
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
