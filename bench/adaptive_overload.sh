#!/usr/bin/env bash
# Adaptive quality against an overload the fixed step cannot hold: a GRID cloth (default
# 512x512; 256x256 is not an overload for the SIMD kernels on an AVX-512 core) at
# h = 5 ms, K = 10 on one thread, driven by two TUIO hands (tools/synthetic_bridge.py) for
# SECONDS of wall time, once with sim.quality = "fixed" and once "adaptive" down a ladder
# from that setting; then the adaptive recording replayed; then the default curtain,
# adaptive, on an idle machine. Prints a Markdown table and fails (exit 1) when adaptive
# drops more than 1 % of the wall time, its replay does not end in its state_hash (compared
# when it dropped none), or the idle run leaves level 0. Both runs cap a frame at MAX_SUBSTEPS substeps (default 20: 100 ms
# at h = 5 ms; at 5, a 25 ms stall of a shared host already drops time, and a run that
# drops any time does not replay bit for bit). Usage:
#   bench/adaptive_overload.sh [SECONDS] [BIN]   (default 60 s, build/bin/curtain)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bin=${2:-build/bin/curtain}
grid=${GRID:-512x512}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
port=$((20000 + RANDOM % 20000))
ladder='[[5, 10], [10, 5], [15, 3], [20, 2], [30, 1]]'
common=(--headless --set "osc.ports=[$port]" --set log.status_s=0 --set 'osc.synapse_keepalive=""'
  --set cloth.columns=${grid%x*} --set cloth.rows=${grid#*x} --set sim.timestep_ms=5 --set sim.iterations=10 --set sim.threads=1
  --set tear.distance=100 --set sim.max_substeps=${MAX_SUBSTEPS:-20} --set "sim.ladder=$ladder")
field() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); v=d
for k in sys.argv[2].split('.'): v=v[k]
print(v)" "$1" "$2"; }

# One live run of $seconds with hands moving the whole time; $1 names it, the rest are --set values.
live() {
  local name=$1
  shift
  "$bin" run "${common[@]}" "$@" --duration "$seconds" --state-out "$dir/$name.json" --record "$dir/$name.pcap" \
    2>"$dir/$name.log" &
  local pid=$!
  sleep 1
  /usr/bin/python3 tools/synthetic_bridge.py --dialect tuio --port "$port" --duration "$((seconds - 2))" --speed 1 >/dev/null
  wait "$pid"
}

echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) cores," \
  "load average $(cut -d' ' -f1-3 /proc/loadavg)"
live fixed --set 'sim.quality="fixed"'
live adaptive --set 'sim.quality="adaptive"'
"$bin" replay "$dir/adaptive.pcap" "${common[@]:1}" --set 'sim.quality="adaptive"' \
  --stop-at "$(field "$dir/adaptive.json" sim_time_s)" --state-out "$dir/replayed.json" 2>"$dir/replay.log"

echo
echo "| mode | wall s | sim s | dropped s | dropped % of wall | level changes | sim s at each level |"
echo "|---|---|---|---|---|---|---|"
for mode in fixed adaptive; do
  f="$dir/$mode.json"
  wall=$(field "$f" wall_time_s) dropped=$(field "$f" dropped_time_s)
  levels=$([ "$mode" = adaptive ] && field "$f" quality.seconds_at_level || echo "-")
  changes=$([ "$mode" = adaptive ] && field "$f" quality.changes || echo "-")
  printf "| %s | %.1f | %.1f | %.2f | %.2f | %s | %s |\n" "$mode" "$wall" "$(field "$f" sim_time_s)" "$dropped" \
    "$(python3 -c "print(100 * $dropped / $wall)")" "$changes" "$levels"
done
echo
echo "ladder: $ladder"
grep "quality: level" "$dir/adaptive.log" | sed 's/^/  /' | head -20

status=0
live_hash=$(field "$dir/adaptive.json" state_hash) replay_hash=$(field "$dir/replayed.json" state_hash)
echo "adaptive state_hash $live_hash, replayed $replay_hash"
if [ "$(field "$dir/adaptive.json" dropped_time_s)" = 0.0 ]; then
  [ "$live_hash" = "$replay_hash" ] || { echo "FAIL: the replay did not end in the live run's state_hash"; status=1; }
else
  echo "(adaptive dropped some time, so its recording cannot replay bit for bit: hashes not compared)"
fi
python3 -c "import sys; sys.exit(0 if $(field "$dir/adaptive.json" dropped_time_s) <= 0.01 * $(field "$dir/adaptive.json" wall_time_s) else 1)" ||
  { echo "FAIL: adaptive dropped more than 1 % of the wall time"; status=1; }

# The default curtain, adaptive, with nobody in front of it: it never leaves level 0.
"$bin" run --headless --set "osc.ports=[$port]" --set log.status_s=0 --set 'sim.quality="adaptive"' \
  --duration "$((seconds / 3))" --state-out "$dir/idle.json" 2>/dev/null
echo "idle default curtain, adaptive, $((seconds / 3)) s: $(field "$dir/idle.json" quality.changes) level changes"
[ "$(field "$dir/idle.json" quality.changes)" = 0 ] || { echo "FAIL: an idle default curtain left level 0"; status=1; }
exit $status
