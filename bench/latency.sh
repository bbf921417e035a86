#!/usr/bin/env bash
# Latency from a datagram's arrival at the socket to its substep and to its frame
# (docs/performance.md, Latency): RUNS runs of `curtain run` fed by one /curtain/pointer hand at
# 60 Hz over loopback for SECONDS, each printing the state file's latency.* (ms), then
# the median of each figure over the runs.
# Usage: bench/latency.sh [headless|window] [RUNS] [SECONDS] [BIN]
#   (default headless, 5 runs, 5 s, build/bin/curtain). `window` runs under xvfb-run -a.
# Extra --set arguments for curtain go in SETS, e.g. SETS="--set sim.timestep_ms=5".
# XVFB_SCREEN sets the window mode's screen (e.g. 3840x1080x24), xvfb-run's own otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-headless}
runs=${2:-5}
seconds=${3:-5}
bin=${4:-build/bin/curtain}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
port=$(python3 -c 'import socket; s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')

# One hand circling at 60 Hz: /curtain/pointer ,sff hand x y.
sender() {
  python3 - "$port" "$seconds" <<'EOF'
import math, socket, struct, sys, time
port, seconds = int(sys.argv[1]), float(sys.argv[2])
def s(t): b = t.encode() + b"\0"; return b + b"\0" * (-len(b) % 4)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
start = time.monotonic()
i = 0
while True:
    due = start + i / 60.0
    if due - start > seconds: break
    time.sleep(max(0.0, due - time.monotonic()))
    a = i / 60.0
    sock.sendto(s("/curtain/pointer") + s(",sff") + s("hand") +
                struct.pack(">ff", 0.5 + 0.3 * math.cos(a), 0.5 + 0.3 * math.sin(a)), ("127.0.0.1", port))
    i += 1
EOF
}

for ((r = 0; r < runs; r++)); do
  state="$tmp/state-$r.json"
  cmd=("$bin" run --duration "$(awk -v s="$seconds" 'BEGIN {print s + 1.5}')" --state-out "$state"
       --set "osc.ports=[$port]" --set log.status_s=0 ${SETS:-})
  if [[ $mode == window ]]; then
    xvfb=(xvfb-run -a)
    [[ -n ${XVFB_SCREEN:-} ]] && xvfb+=(-s "-screen 0 $XVFB_SCREEN -noreset")
    "${xvfb[@]}" "${cmd[@]}" --set 'render.window="required"' 2>"$tmp/err-$r" &
  else
    "${cmd[@]}" --headless 2>"$tmp/err-$r" &
  fi
  pid=$!
  # Wait until it listens (its log line), then send.
  for ((w = 0; w < 100; w++)); do grep -q "curtain running" "$tmp/err-$r" 2>/dev/null && break; sleep 0.1; done
  sender
  wait "$pid"
  python3 - "$state" <<'EOF'
import json, sys
l = json.load(open(sys.argv[1]))["latency"]
print(" ".join(f"{k.removesuffix('_ms')}: p50 {v['p50']:.2f} p99 {v['p99']:.2f} max {v['max']:.2f} ms (n {v['count']})"
               for k, v in l.items()))
EOF
done | tee "$tmp/runs"
echo "median of $runs runs ($mode, $seconds s at 60 Hz):"
python3 - "$tmp/runs" <<'EOF'
import re, statistics, sys
rows = [re.findall(r"(\w+): p50 ([\d.]+) p99 ([\d.]+) max ([\d.]+)", line) for line in open(sys.argv[1])]
for i, name in enumerate(n for n, *_ in rows[0]):
    med = [statistics.median(float(r[i][j]) for r in rows) for j in (1, 2, 3)]
    print(f"  {name}: p50 {med[0]:.2f} p99 {med[1]:.2f} max {med[2]:.2f} ms")
EOF
