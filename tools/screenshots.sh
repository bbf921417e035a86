#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ (the README's and the docs') from a real
# window on Xvfb + Mesa: the default curtain at rest, one torn by a real mouse (xdotool)
# with the HUD on, and a recorded Kinect session (Synapse) replayed in the window with
# each hand's marker; then one picture per render.style, each swept and cut by the same
# mouse drags (the shaded and textured ones from config/textured.toml, with its backdrop
# behind the tear); then the raw-input overlay and curtain calibrate's screen.
# Needs a build (tools/run or tools/test first) and the test packages (tools/setup --test).
set -euo pipefail
cd "$(dirname "$0")/.."
screen=(-a -s "-screen 0 1280x720x24 -noreset")
xvfb-run "${screen[@]}" build/bin/curtain run --set 'osc.ports=[]' --stop-at 4 \
  --screenshot docs/images/curtain-default.png >/dev/null 2>&1
state=$(mktemp --suffix=.json)
xvfb-run "${screen[@]}" tests/e2e/mouse_drag.sh build/bin/curtain "$state" docs/images/curtain-torn-hud.png \
  --set 'osc.ports=[]' --set render.hud=true >/dev/null 2>&1
rm -f "$state"
xvfb-run "${screen[@]}" build/bin/curtain replay tests/data/sessions/armsup.synapse.pcap --window --stop-at 3 \
  --screenshot docs/images/curtain-replay-hands.png >/dev/null 2>&1
for style in lines shaded textured; do
  config=()
  [[ $style == lines ]] || config=(--config config/textured.toml --set "render.style=$style")
  state=$(mktemp --suffix=.json)
  xvfb-run "${screen[@]}" tests/e2e/mouse_drag.sh build/bin/curtain "$state" "docs/images/curtain-style-$style.png" \
    "${config[@]}" --set 'osc.ports=[]' --set render.markers=false >/dev/null 2>&1
  rm -f "$state"
done
# The raw-input overlay with a Kinect v2 hand the depth gate rejects (python3-liblo sends
# it), and curtain calibrate's first target (docs/calibration.md).
port=19555
xvfb-run "${screen[@]}" build/bin/curtain run --duration 4 --screenshot docs/images/curtain-raw-overlay.png \
  --set "osc.ports=[$port]" --set render.raw_overlay=true --set render.markers=false --set sim.gravity_enabled=false \
  --set 'mapping.kinectv2.gate="depth"' --set mapping.kinectv2.gate_max_m=1.5 \
  --set 'mapping.kinectv2.transform=[1.0, 0, 60, 0, 1.0, 40, 0, 0, 1]' >/dev/null 2>&1 &
sleep 1.5
/usr/bin/python3 - "$port" <<'PY'
import liblo, sys, time
target = liblo.Address('127.0.0.1', int(sys.argv[1]), liblo.UDP)
end = time.monotonic() + 2
while time.monotonic() < end:
    liblo.send(target, '/bodies/1/joints/HandRight', ('f', 0.0), ('f', 0.15), ('f', 2.0), 'Tracked')
    time.sleep(1 / 30)
PY
wait
never=$(mktemp --suffix=.toml)
xvfb-run "${screen[@]}" build/bin/curtain calibrate --dialect kinectv2 --out "$never" --timeout-s 2 \
  --screenshot docs/images/curtain-calibrate.png --set "osc.ports=[$port]" >/dev/null 2>&1 || true
rm -f "$never"
echo "wrote docs/images/curtain-default.png, docs/images/curtain-torn-hud.png, docs/images/curtain-replay-hands.png," \
  "docs/images/curtain-style-{lines,shaded,textured}.png, docs/images/curtain-raw-overlay.png and docs/images/curtain-calibrate.png"
