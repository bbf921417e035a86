#!/usr/bin/env bash
# Regenerates the README's pictures (docs/*.png) from a real window on Xvfb + Mesa:
# the default curtain at rest, one torn by a real mouse (xdotool) with the HUD on, and a
# recorded Kinect session (Synapse) replayed in the window with each hand's marker.
# Needs a build (tools/run or tools/test first) and the test packages (tools/setup --test).
set -euo pipefail
cd "$(dirname "$0")/.."
screen=(-a -s "-screen 0 1280x720x24 -noreset")
xvfb-run "${screen[@]}" build/bin/curtain run --set 'osc.ports=[]' --stop-at 4 \
  --screenshot docs/curtain-default.png >/dev/null 2>&1
state=$(mktemp --suffix=.json)
xvfb-run "${screen[@]}" tests/app/mouse_drag.sh build/bin/curtain "$state" docs/curtain-torn-hud.png \
  --set 'osc.ports=[]' --set render.hud=true >/dev/null 2>&1
rm -f "$state"
xvfb-run "${screen[@]}" build/bin/curtain replay tests/data/sessions/armsup.synapse.pcap --window --stop-at 3 \
  --screenshot docs/curtain-replay-hands.png >/dev/null 2>&1
echo "wrote docs/curtain-default.png, docs/curtain-torn-hud.png and docs/curtain-replay-hands.png"
