#!/usr/bin/env bash
# A season in minutes: DAYS simulated days (default 7) of visitor traffic through the live
# server's path on a virtual clock (tests/gallery/week_soak.hpp): the shipped sessions in
# turn with gaps of minutes to hours, decoded as the network thread decodes them into a
# recording rotating at record.rotate_mb = 1 with record.keep = 4, the config file rewritten
# and reloaded every morning (every fourth one first with an error), auto-reset on. Prints
# the CPU and the load, a line per simulated day, then the report: wall and sim time, RSS
# (at the start, each day, the peak), every counter, the recordings left, and each promise
# that broke. Exits 1 when one broke, 2 when it could not start; a crash is the shell's
# report of the signal.
# Usage: bench/week_soak.sh [DAYS] [BIN]   (default 7, build/bin/curtain_week_soak; a
# fraction of a day runs from midnight). Needs the Release build (cmake --build --preset release).
set -euo pipefail
cd "$(dirname "$0")/.."
days=${1:-7}
bin=${2:-build/bin/curtain_week_soak}
[[ -x "$bin" ]] || { echo "week_soak.sh: $bin is missing: cmake --build --preset release" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || uname -m)
echo "CPU: $cpu, $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
status=0
"$bin" "$days" tests/data/sessions "$dir" || status=$?
echo "load average at the end $(cut -d' ' -f1-3 /proc/loadavg)"
if ((status > 128)); then echo "crashed: signal $((status - 128))"; fi
exit "$status"
