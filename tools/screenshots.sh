#!/usr/bin/env bash
# Regenerates the README's pictures (docs/*.png) from a real window on Xvfb + Mesa:
# the default curtain at rest, and one torn by a real mouse (xdotool) with the HUD on.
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
echo "wrote docs/curtain-default.png and docs/curtain-torn-hud.png"
