#!/usr/bin/env bash
# What projection mapping costs (docs/performance.md, Projection mapping): the window's
# frame at 1920x1080 per output with no [[render.output]] table, one keystoned output and
# two blended ones side by side (curtain_warp_bench under Xvfb: Mesa llvmpipe), the CPU
# rasteriser's output picture with and without its warp, and the frames' latency
# (latency.arrival_to_frame_ms) with no table, one output and two (bench/latency.sh window).
# Usage: bench/warp.sh [REPETITIONS] [LATENCY_RUNS] (default 5 and 3). Prints the CPU and
# the load average first: on a shared host both figures move with the load.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-5}
runs=${2:-3}
grep -m1 "model name" /proc/cpuinfo
echo "cores: $(nproc); load average: $(cut -d' ' -f1-3 /proc/loadavg)"
xvfb-run -a -s "-screen 0 3840x1080x24 -noreset" build/bin/curtain_warp_bench \
  --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_enable_random_interleaving=true 2>/dev/null | grep -E "_median|Benchmark"

output() {  # index, display_rect x, world_rect
  echo "--set render.output.$1.display_rect=[$2,0,1920,1080] --set render.output.$1.size=[1920,1080]" \
       "--set render.output.$1.world_rect=$3 --set render.output.$1.corners=[140,60,1800,10,1900,1070,40,1000]"
}
echo "latency, no table (the letterboxed window, fullscreen 1920x1080):"
XVFB_SCREEN=1920x1080x24 SETS="--set render.vsync=false --set render.fullscreen=true" \
  bench/latency.sh window "$runs" 5 | tail -3
echo "latency, one output (1920x1080, keystoned):"
XVFB_SCREEN=3840x1080x24 SETS="--set render.vsync=false $(output 0 0 '[0,0,640,480]')" \
  bench/latency.sh window "$runs" 5 | tail -3
echo "latency, two outputs (3840x1080, blended over world x 240..400):"
XVFB_SCREEN=3840x1080x24 SETS="--set render.vsync=false $(output 0 0 '[0,0,400,480]') $(output 1 1920 '[240,0,400,480]')" \
  bench/latency.sh window "$runs" 5 | tail -3
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
