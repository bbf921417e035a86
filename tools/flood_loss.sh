#!/usr/bin/env bash
# Measures datagram loss when a second process floods curtain's live port for 5 s.
# A benchmark, not a test: the numbers depend on the machine. Usage:
#   tools/flood_loss.sh [SECONDS] [RATE_PER_S]   (RATE 0 or absent: as fast as possible)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-5}
rate=${2:-0}
port=$(( 20000 + RANDOM % 20000 ))
state=$(mktemp --suffix=.json)
build/bin/curtain run --headless --set "osc.ports=[$port]" --set 'osc.synapse_keepalive=""' \
  --set log.status_s=0 --set input.max_sources=64 --state-out "$state" 2>/dev/null &
pid=$!
sleep 0.5
result=$(build/bin/curtain_udp_flood "$port" "$seconds" "$rate")
sleep 0.5
kill -TERM "$pid"
wait "$pid" || true
received=$(python3 -c "import json,sys; print(json.load(open('$state'))['osc']['datagrams'])")
sent=$(echo "$result" | sed -E 's/.*sent=([0-9]+).*/\1/')
echo "$result"
python3 - "$sent" "$received" <<'PY'
import sys
sent, received = int(sys.argv[1]), int(sys.argv[2])
lost = sent - received
print(f"received={received} lost={lost} ({100.0 * lost / max(sent, 1):.3f} %)")
PY
rm -f "$state"
