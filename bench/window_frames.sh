#!/usr/bin/env bash
# Dropped time in a window (docs/performance.md, Dropped time in a window): the default
# cloth in a real `curtain run` window for SECONDS on its own Xvfb under openbox, the mouse
# dragging across it the whole time as a hand does (xdotool, one motion event per frame,
# the left button held over the cloth, let go and pressed again every few seconds). Prints
# the machine, the GL renderer, the state file's dropped_time_s, the frame intervals and
# the drawing in each (p50, p99, max ms), and the reason curtain gave for the last frame
# that dropped time. On an idle machine dropped_time_s is 0.
# Usage: bench/window_frames.sh [SECONDS] [BIN]   (default 60 s, build/bin/curtain)
# Extra --set arguments for curtain go in SETS, e.g. SETS="--set render.vsync=false".
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bin=${2:-build/bin/curtain}
for tool in Xvfb openbox xdotool python3; do
  command -v "$tool" >/dev/null || { echo "window_frames.sh: $tool is not installed (tools/setup)" >&2; exit 2; }
done
tmp=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT

# A free display number, its server, and openbox on it.
display=400
while [[ -e /tmp/.X$display-lock || -e /tmp/.X11-unix/X$display ]]; do display=$((display + 1)); done
Xvfb ":$display" -screen 0 1280x800x24 -nolisten tcp -noreset 2>"$tmp/xvfb.err" &
pids+=($!)
for ((i = 0; i < 100; i++)); do [[ -e /tmp/.X11-unix/X$display ]] && break; sleep 0.05; done
export DISPLAY=":$display"
unset WAYLAND_DISPLAY SDL_VIDEODRIVER
openbox >"$tmp/openbox.err" 2>&1 &
pids+=($!)
timeout 20 xdotool search --sync --class Openbox >/dev/null

state="$tmp/state.json"
# shellcheck disable=SC2086 # SETS is split into --set arguments on purpose
"$bin" run --state-out "$state" \
  --set 'osc.ports=[]' --set 'render.window="required"' --set log.status_s=0 ${SETS:-} 2>"$tmp/curtain.err" &
curtain=$!
pids+=("$curtain")
# The window once curtain runs (SDL may make and drop a window while it opens one).
for ((i = 0; i < 300; i++)); do grep -qs "curtain running" "$tmp/curtain.err" && break; sleep 0.1; done
window=$(timeout 30 xdotool search --sync --name '^curtain$' | head -n 1)
[[ -n "$window" ]] || { echo "window_frames.sh: no curtain window appeared" >&2; cat "$tmp/curtain.err" >&2; exit 1; }

# The hand: figure-of-eight sweeps over the cloth (x 120-520, y 25-305 in the default
# 640 x 480 window), a motion every 1/60 s, the button released and pressed again every 4 s.
python3 - "$window" "$seconds" >"$tmp/hand.xdo" <<'EOF'
import math, sys
window, seconds = sys.argv[1], float(sys.argv[2])
frame = 1 / 60
lines = ["sleep 0.5", f"mousemove --window {window} 320 150", "mousedown 1"]
frames = int(seconds / frame)
for i in range(frames):
    t = i * frame
    x = 320 + 180 * math.sin(t * 1.3)
    y = 165 + 110 * math.sin(t * 2.6)
    lines.append(f"mousemove --window {window} {x:.0f} {y:.0f}")
    lines.append(f"sleep {frame:.4f}")
    if i % 240 == 239:
        lines += ["mouseup 1", "sleep 0.05", "mousedown 1"]
lines.append("mouseup 1")
print("\n".join(lines))
EOF
timeout $((${seconds%.*} + 30)) xdotool "$tmp/hand.xdo"
kill -TERM "$curtain"  # it writes the state file and exits 0
wait "$curtain" || { echo "window_frames.sh: curtain failed" >&2; cat "$tmp/curtain.err" >&2; exit 1; }

cpu=$(awk -F': *' '/^model name/ {print $2; exit}' /proc/cpuinfo)
renderer=$(grep -o 'window: OpenGL on .*' "$tmp/curtain.err" | head -n 1 | sed 's/^window: OpenGL on //')
echo "machine: ${cpu:-unknown CPU}, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
echo "renderer: ${renderer:-unknown}"
python3 - "$state" "$seconds" <<'EOF'
import json, sys
s, seconds = json.load(open(sys.argv[1])), float(sys.argv[2])
print(f"{s['wall_time_s']:.1f} s in a window, {seconds:g} s of it dragging, {s['frames']} frames: "
      f"dropped_time_s {s['dropped_time_s']:.3f}")
for key, name in (("frame_ms", "frame interval"), ("frame_draw_ms", "drawing")):
    f = s[key]
    print(f"  {name}: p50 {f['p50']:.2f} p99 {f['p99']:.2f} max {f['max']:.2f} ms (n {f['count']})")
if s["dropped_why"]:
    print(f"  the last frame that dropped time: {s['dropped_why']}")
EOF
grep 'dropped .* s of sim time' "$tmp/curtain.err" || true
