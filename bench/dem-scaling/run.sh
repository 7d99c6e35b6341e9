#!/usr/bin/env bash
# Sphere-steps per second of pancoat's DEM against the tablet count: 250,
# 1000, 4000 and 16000 flat 7-sphere tablets in pans scaled by
# (N / 1000)^(1/3) (the same fill), at the quick preset, 1 and 2 threads,
# with the peak memory of each run. Run from the repository root:
#
#     bench/dem-scaling/run.sh [COUNTS]     # default "250 1000 4000 16000"; ~8 min
#
# STEPS (default 1000) and REPEATS (3) set the timed steps per run.
set -euo pipefail
counts=${1:-"250 1000 4000 16000"}
steps=${STEPS:-1000}
repeats=${REPEATS:-3}
cargo build --release --locked -p pancoat-dem --example bench_pan >&2
bench=target/release/examples/bench_pan
echo "| tablets | spheres | threads | sphere-steps/s | per sphere-step (ns) | contacts | peak memory (MB) |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for n in $counts; do
  "$bench" --tablets "$n" --steps "$steps" --repeats "$repeats" 2>/dev/null |
    sed -n 's/.*tablets=\([0-9]*\) threads=\([0-9]*\) .*sphere_steps_per_s=\([^ ]*\) contacts=\([^ ]*\) .*peak_rss_mb=\([^ ]*\).*/\1 \2 \3 \4 \5/p' |
    while read -r tablets threads rate contacts rss; do
      awk -v t="$tablets" -v th="$threads" -v r="$rate" -v c="$contacts" -v m="$rss" \
        'BEGIN { printf "| %d | %d | %d | %.3g | %.1f | %d | %.1f |\n", t, 7 * t, th, r, 1e9 / r, c, m }'
    done
done
