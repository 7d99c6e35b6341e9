#!/bin/bash
# pancoat's DEM against LIGGGHTS 3.8 on the same case, same machine, one invocation.
# usage: bench/dem-vs-liggghts/run.sh [WORKDIR]      (from the repository root or anywhere)
#   env: STEPS (measured steps per run, default 10000), REPEATS (runs per code and thread
#   count, default 3; medians are reported)
# The case (../shared/anchors): 1000 flat tablets as the 7-sphere clump tablet7.multisphere,
# drum R 35.8 mm x L 150 mm at 20 rpm, E 5 GPa / 210 GPa, nu 0.3, e 0.74, mu 0.74, dt 1e-6 s,
# from a settled rotating bed; and the same with 7000 loose spheres (liggghts_spheres).
# LIGGGHTS: soft settle, stiffness ramp (the anchors' run.sh), then REPEATS x (5000 warm-up
# steps + STEPS timed; `Loop time`). pancoat: crates/dem/examples/bench_pan (fill and settle
# at the quick preset, carried over to the study's stiffness, warm-up, REPEATS x STEPS timed,
# 1 and 2 threads). Prints wall s, CPU s, sphere-steps/s, mean contacts and the ratio to
# LIGGGHTS on one rank; the last line is `ratio_1thread=X ratio_2threads=Y` (tablets).
# About 15 minutes on the 2-core reference machine.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
anchors="$root/../shared/anchors"
work="${1:-$(mktemp -d)}"
steps="${STEPS:-10000}"
repeats="${REPEATS:-3}"
[[ -d "$anchors" ]] || { echo "run.sh: $anchors not found (the shared/ folder beside the repository)" >&2; exit 2; }
if ! command -v liggghts >/dev/null 2>&1; then
  apt-get update >/dev/null && apt-get install -y liggghts >/dev/null
fi
(cd "$root" && cargo build --release --locked -p pancoat-dem --example bench_pan >&2)
mkdir -p "$work"
rm -rf "$work/anchors"; cp -r "$anchors" "$work/anchors"; chmod -R u+w "$work/anchors"
results="$work/results.txt"; : > "$results"

# LIGGGHTS: one case folder, its run.sh for settle and ramp, then timed repeats.
liggghts_case() {
  local case="$1" dir="$work/anchors/$2"
  (cd "$dir" && ./run.sh settle >&2 && NWARM=5000 NMEAS="$steps" ./run.sh real >&2)
  for k in $(seq 2 "$repeats"); do
    (cd "$dir" && /usr/bin/time -f "TIME wall=%e user=%U sys=%S" -o "out/time.real$k" \
      liggghts -in in.rotate -log "out/log.real$k" -var nwarm 5000 -var nmeas "$steps" \
      -var tag "real$k" -var restart out/after_rampB.restart > "out/screen.real$k" 2>&1)
  done
  python3 "$here/parse_liggghts.py" "$case" "$dir/out" "$repeats" >> "$results"
}
liggghts_case tablets liggghts
liggghts_case spheres liggghts_spheres

"$root/target/release/examples/bench_pan" --steps "$steps" --repeats "$repeats" --dt 1e-6 --stiffness 1 >> "$results"
"$root/target/release/examples/bench_pan" --steps "$steps" --repeats "$repeats" --dt 1e-6 --stiffness 1 --spheres >> "$results"
python3 "$here/report.py" "$results"
