#!/usr/bin/env bash
# Drives a real curtain window with real X input, as a visitor with a mouse would: starts
# `curtain run`, waits for its window, makes a left drag (influence) and a right drag (tear)
# with xdotool (XTest events, through the X server into SDL), then stops curtain with
# SIGTERM so it writes its state file and screenshot. Run it under xvfb-run.
# Usage: mouse_drag.sh CURTAIN STATE.json SHOT.png [curtain run args...]
set -euo pipefail
curtain=$1 state=$2 shot=$3
shift 3
"$curtain" run --state-out "$state" --screenshot "$shot" "$@" &
pid=$!
trap 'kill -KILL $pid 2>/dev/null || true' EXIT
window=$(timeout 30 xdotool search --sync --name '^curtain$' | head -n 1)
[[ -n "$window" ]] || { echo "mouse_drag.sh: no curtain window appeared" >&2; exit 1; }
sleep 0.5  # mapped and drawn at least once

# drag BUTTON X0 Y0 X1 Y1: press, 20 moves 20 ms apart, release (window coordinates).
drag() {
  local button=$1 x0=$2 y0=$3 x1=$4 y1=$5 steps=20
  xdotool mousemove --window "$window" "$x0" "$y0"
  sleep 0.05
  xdotool mousedown "$button"
  sleep 0.05
  for ((i = 1; i <= steps; ++i)); do
    xdotool mousemove --window "$window" $((x0 + (x1 - x0) * i / steps)) $((y0 + (y1 - y0) * i / steps))
    sleep 0.02
  done
  xdotool mouseup "$button"
  sleep 0.1
}
# The default 640x480 window shows the world box 1:1; the cloth spans x 120-520, y 25-305.
drag 1 200 150 440 180  # left: sweep across the middle
drag 3 320 60 330 250   # right: cut down through it
sleep 0.3
kill -TERM "$pid"
wait "$pid"
