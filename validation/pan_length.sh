#!/bin/bash
# The cone rays against the pan's length: does the bed reaching the nozzle plane bias them?
# usage: pan_length.sh OUT [SHAPES] [LENGTHS_MM] [SEEDS] [DURATION_S]
#   For every shape (default "flat star", the two whose cone sample ratio failed in the 150 mm
#   pan), pan length (default "150 200 250 300") and seed (default "1 2"): fills, settles and
#   rotates 1000 tablets with the shape's default clump for DURATION_S (default 3) at the quick
#   preset and sweeps 30 and 60 degrees with RAYS rays of each type per frame (default 60; the
#   study's 6 leave a 4-8 % sampling error on the sample ratio). The pan's radius and speed and the
#   nozzle (on the axis at mid-length, the study's "centre of the drum") stay as in the defaults:
#   a longer pan holds the same tablets in a shallower bed, further from the nozzle.
#   A case whose sweep.json exists is skipped, so a stopped study goes on where it stopped.
#   Outputs: OUT/SHAPE-LLENGTH-sSEED/{config.toml,trajectory.pctraj,sweep.json}.
#   Tabulate with: python3 validation/pan_length.py OUT
#   PANCOAT=path runs another build.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
if [[ $# -lt 1 ]]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out="$1"; shapes="${2:-flat star}"; lengths="${3:-150 200 250 300}"; seeds="${4:-1 2}"
duration="${5:-3}"
pancoat="${PANCOAT:-$root/target/release/pancoat}"
[[ -x "$pancoat" ]] || (cd "$root" && cargo build --release -p pancoat --locked)
mkdir -p "$out"
for seed in $seeds; do
  for shape in $shapes; do
    for length in $lengths; do
      dir="$out/$shape-L$length-s$seed"
      [[ -f "$dir/sweep.json" ]] && continue
      mkdir -p "$dir"
      printf 'seed = %s\n[tablets]\nshape = "%s"\n[pan]\nlength_mm = %s\n[dem]\nduration_s = %s\n' \
        "$seed" "$shape" "$length" "$duration" > "$dir/config.toml"
      "$pancoat" simulate "$dir/config.toml" --out "$dir" --quiet --force
      "$pancoat" sweep "$dir/trajectory.pctraj" --spray-angle 30 --spray-angle 60 --rays "${RAYS:-60}" \
        --out "$dir" --force > "$dir/sweep.txt" 2> "$dir/sweep.log"
      echo "pan_length.sh: $shape, $length mm, seed $seed done"
    done
  done
done
echo "pan_length.sh: done in $out"
