#!/bin/sh
# The speed/accuracy figures of docs/performance.md, from curtain sweep:
#   settle       the default curtain falling from rest and settling, the sweep's defaults
#                (5 s; h in {2.5, 5, 10, 15, 20, 30} ms, K in {1, 2, 3, 5, 10, 20}): CSV,
#                plot and printed report in docs/results/sweep-settle.{csv,png,txt};
#   convergence  every shipped session, both pointer profiles: 0.5 s horizons, K = 3,
#                h in {20, 10, 5, 2.5} ms; prints the mean window RMS error per h and the
#                observed order log2(e(2h) / e(h)) of each halving;
#   scenes       the default curtain (armsup.synapse), a 256x256 cloth (the same session,
#                spacing 1.5) and the two scripted hands (--scene hands), both profiles,
#                0.3 s horizons over every h in {2.5, 5, 10, 15, 20, 30} ms and K in
#                {1, 2, 3, 5, 10}: CSV, plot and printed report (front, stage costs,
#                recommendation) in docs/results/sweep-<scene>-<profile>.{csv,png,txt};
#   ladder       the default sim.ladder: the default curtain under the scripted hands, 120 s
#                on 0.5 s horizons (0.54 s: whole substeps of every h), from the fixed default
#                (h = 15 ms, K = 3) down: h in {15, 20, 30} ms, K in {1, 2, 3}; the fragment
#                (each level's cost, error against level 0, and tearing on --scene tear) in
#                docs/results/sweep-ladder.toml, the sweep in docs/results/sweep-ladder.{csv,png,txt}.
# Usage: bench/sweep_scenes.sh [settle|convergence|scenes|ladder|all]   (CURTAIN=path/to/curtain)
set -eu
cd "$(dirname "$0")/.."
bin=${CURTAIN:-build/bin/curtain}
what=${1:-all}
sessions=tests/data/sessions
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

convergence() {
  echo "session profile e20 e10 e5 e2.5 order(20/10) order(10/5) order(5/2.5) ratio(20/2.5)"
  for f in "$sessions"/*.pcap; do
    for profile in original smooth; do
      "$bin" sweep --session "$f" --seconds 10 --horizon 0.5 --timesteps-ms 20,10,5,2.5 --iterations 3 \
        --repeats 1 --set pointer.profile=$profile --csv "$tmp/c.csv" >/dev/null 2>"$tmp/c.log" ||
        { cat "$tmp/c.log"; exit 1; }
      # Rows are h ascending: 2.5, 5, 10, 20; column 5 is rms_error (the mean window's).
      awk -F, -v name="$(basename "$f" .pcap)" -v profile=$profile '
        NR > 1 { e[NR - 1] = $5 }
        END {
          printf "%s %s %.3g %.3g %.3g %.3g %.2f %.2f %.2f %.1f\n", name, profile, e[4], e[3], e[2], e[1],
                 log(e[4] / e[3]) / log(2), log(e[3] / e[2]) / log(2), log(e[2] / e[1]) / log(2), e[4] / e[1]
        }' "$tmp/c.csv"
    done
  done
}

settle() {
  base=docs/results/sweep-settle
  "$bin" sweep --csv "$base.csv" --plot "$base.png" >"$base.txt"
  echo "wrote $base.csv $base.png $base.txt"
}

scene() {  # name, then the sweep's scene arguments
  name=$1
  shift
  for profile in original smooth; do
    base=docs/results/sweep-$name-$profile
    "$bin" sweep "$@" --horizon 0.3 --timesteps-ms 2.5,5,10,15,20,30 --iterations 1,2,3,5,10 \
      --error-budget 5 --set pointer.profile=$profile --csv "$base.csv" --plot "$base.png" >"$base.txt"
    echo "wrote $base.csv $base.png $base.txt"
  done
}

scenes() {
  scene default --session "$sessions/armsup.synapse.pcap" --seconds 10
  scene 256x256 --session "$sessions/armsup.synapse.pcap" --seconds 5 --grid 256x256 --set cloth.spacing=1.5
  scene hands --scene hands --seconds 9
}

# Level 0 must be the fixed default, so that adaptive on an idle machine runs as fixed: no
# setting more accurate than it is swept, and none with a smaller h (which would keep less
# catch-up a frame at the same sim.max_substeps).
ladder() {
  base=docs/results/sweep-ladder
  "$bin" sweep --scene hands --seconds 120 --repeats 9 --timesteps-ms 15,20,30 --iterations 1,2,3 \
    --csv "$base.csv" --plot "$base.png" --ladder "$base.toml" >"$base.txt"
  echo "wrote $base.toml $base.csv $base.png $base.txt"
}

case $what in
  settle) settle ;;
  convergence) convergence ;;
  scenes) scenes ;;
  ladder) ladder ;;
  all) settle; convergence; scenes; ladder ;;
  *) echo "usage: $0 [settle|convergence|scenes|ladder|all]" >&2; exit 2 ;;
esac
