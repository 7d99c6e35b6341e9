#!/bin/bash
# A bed of a quick-vs-study pair rotated once more at a stiffness between the two.
# usage: stiffness_between.sh OUT SHAPE SEED SCALE TIME_STEP_S [ROTATION_S]
#   Carries the settled bed OUT/SHAPE-sSEED-bed.json that `quick_vs_study.sh OUT SHAPE ... SEED`
#   saved over to both Young's moduli x SCALE (`dem.stiffness_scale`; ramped up in steps of 10)
#   with the time step TIME_STEP_S (`dem.time_step_s`), rotates it ROTATION_S (default 3) and
#   measures it as quick_vs_study.sh does: OUT/SHAPE-sSEED-eSCALE/{bed.json,sweep.json,late/}.
#   quick_vs_study.py sets each such bed against the study bed of its seed (and the quick one).
#   The time step at the study's share of the Rayleigh time (0.24) is 1e-6 s / sqrt(SCALE):
#   1e-5 s at SCALE 0.01. Cost: a flat bed at 0.01 and 1e-5 s about 4 minutes of one core.
#   PANCOAT=path runs another build.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
if [[ $# -lt 5 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out="$1"; shape="$2"; seed="$3"; scale="$4"; dt="$5"; rotation="${6:-3}"
pancoat="${PANCOAT:-$root/target/release/pancoat}"
[[ -x "$pancoat" ]] || (cd "$root" && cargo build --release -p pancoat --locked)
bed="$out/$shape-s$seed-bed.json"
[[ -e "$bed" ]] || { echo "stiffness_between.sh: no settled bed $bed (run quick_vs_study.sh $out $shape 3 1000 $seed first)" >&2; exit 1; }
dir="$out/$shape-s$seed-e$scale"
mkdir -p "$dir"
# The default config with the stiffness and time step set in its [dem] table, and without its
# clump's sphere count (which then follows --shape, as in quick_vs_study.sh's runs).
"$pancoat" config --print-default \
  | awk -v scale="$scale" -v dt="$dt" '/^spheres = / { next } { print } /^\[dem\]$/ { print "stiffness_scale = " scale; print "time_step_s = " dt }' \
  > "$dir/config.toml"
start="$(python3 -c "print(min(1.0, $rotation / 3.0))")"
"$pancoat" simulate "$dir/config.toml" --shape "$shape" --duration "$rotation" --bed "$bed" --out "$dir" --quiet --force
source "$here/measure_bed.sh"
measure_bed "$pancoat" "$dir" "$shape" "$start"
echo "stiffness_between.sh: $shape-s$seed-e$scale done in $out"
