#!/bin/bash
# The quick preset against the study's stiffness on the same settled bed.
# usage: quick_vs_study.sh OUT SHAPE [ROTATION_S] [COUNT] [SEED]
#   Fills and settles SHAPE tablets (default 1000) at the quick preset, saves the bed, rotates it
#   for ROTATION_S (default 3) at the quick preset (E x 1e-3, dt 2.5e-5 s), then carries the same
#   bed over to the study's stiffness (E 5 GPa / 210 GPa, dt 1e-6 s; stiffness ramped in steps of
#   10) and rotates it as long. Each trajectory is converted to CSV for bed_metrics.py and swept
#   at 30 and 60 degrees (thickness ratio with its batch-means standard error).
#   The sweep is made twice: over all frames (sweep.json) and over the frames from the bed
#   metrics' start, t = 1 s (late/sweep.json; the CSV without the earlier frames, swept with
#   --shape SHAPE in the default pan, which is the run's).
#   Outputs: OUT/SHAPE-{quick,study}/{trajectory.pctraj,trajectory.csv,bed.json,sweep.json,late/}; with
#   SEED, OUT/SHAPE-sSEED-{quick,study}/ (one pair of beds per seed: the pairs are replicas).
#   PANCOAT=path runs another build. QUICK_ONLY=1 runs only the quick bed (with SEED: one more
#   quick replica; quick_vs_study.py sets all quick beds against all study beds as well as pair
#   by pair; a quick bed costs about a sixth of a study bed, so extra ones shrink the error).
#   Tabulate with: python3 validation/quick_vs_study.py OUT
#   Run time at the study's stiffness: 3 s of rotation of 1000 tablets is 3e6 steps; with the
#   13-sphere flat clump about 15 minutes on one core of the 2-core reference machine (3,400
#   steps/s; the pair 21 minutes in all, 2026-12-22); 38 minutes on 2026-12-15 with the
#   7-sphere clump and the DEM of then.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
if [[ $# -lt 2 ]]; then
  sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out="$1"; shape="$2"; rotation="${3:-3}"; count="${4:-1000}"; seed="${5:-}"
pancoat="${PANCOAT:-$root/target/release/pancoat}"
name="$shape${seed:+-s$seed}"
[[ -x "$pancoat" ]] || (cd "$root" && cargo build --release -p pancoat --locked)
mkdir -p "$out"
bed="$out/$name-bed.json"
start="$(python3 -c "print(min(1.0, $rotation / 3.0))")"   # bed metrics from 1 s (the bed's start-up excluded)
tag="$name"
source "$here/measure_bed.sh"
run_case() {
  local dir="$out/$tag-$1"; shift
  "$pancoat" simulate --shape "$shape" --tablets "$count" --duration "$rotation" --out "$dir" --quiet --force ${seed:+--seed "$seed"} "$@"
  # The sweep from t = START as well: the pair's beds are alike to the tablet for the first half
  # second, which pulls the pair's difference towards 0.
  measure_bed "$pancoat" "$dir" "$shape" "$start"
}
run_case quick --save-bed "$bed"
[[ "${QUICK_ONLY:-0}" == 1 ]] || run_case study --preset paper --bed "$bed"
echo "quick_vs_study.sh: $name done in $out"
