#!/usr/bin/env bash
# Measures the CPU a curtain at rest with no sources uses: runs it headless, waits until
# the cloth has settled and gone to sleep, then reads its CPU time over a window.
# Usage: tools/idle_cpu.sh [WINDOW_SECONDS] [--set K=V ...]
set -euo pipefail
cd "$(dirname "$0")/.."
window=${1:-10}
shift || true
state=$(mktemp --suffix=.json)
build/bin/curtain run --headless --set 'osc.ports=[]' --set log.status_s=0 --state-out "$state" "$@" 2>/dev/null &
pid=$!
ticks=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
sleep 75                      # settle (the free rows sag to rest, damping is gentle) and fall asleep
a=$(cpu); sleep "$window"; b=$(cpu)
kill -TERM "$pid"; wait "$pid" || true
python3 - "$a" "$b" "$ticks" "$window" "$state" <<'PY'
import json, sys
a, b, ticks, window, state = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
s = json.load(open(state))
print(f"idle CPU: {100.0 * (b - a) / ticks / window:.2f} % of one core over {window:.0f} s "
      f"(asleep: {s['asleep']}, {s['sleeping_substeps']} of {s['substeps']} substeps slept)")
PY
rm -f "$state"
