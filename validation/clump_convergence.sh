#!/bin/bash
# Convergence of the results in the clump's sphere count.
# usage: clump_convergence.sh OUT [SHAPES] [COUNTS] [SEEDS] [DURATION_S] [EXTRA_TOML]
#   For every shape (default "biconvex flat ellipse star"), sphere count (default "7 10 13 19 30")
#   and seed (default "1 2 3"): fills, settles and rotates 1000 tablets for DURATION_S (default 6)
#   at the quick preset with `[tablets] spheres = N`, converts the trajectory for bed_metrics.py
#   (bed centre of mass and dynamic angle of repose from t = 1 s) and sweeps it from 20 to 90
#   degrees (thickness ratio with its batch-means standard error, the angle where it crosses 1).
#   EXTRA_TOML is appended to every config (e.g. '[pan]\nlength_mm = 200').
#   A case whose sweep.json exists is skipped, so a stopped study goes on where it stopped; a case
#   another worker holds (its folder's .lock) is skipped too, so several workers may share OUT
#   (e.g. two with RAYON_NUM_THREADS=1 on a 2-core machine, seeds in opposite orders). A worker that
#   was killed leaves its .lock: remove it before starting again.
#   Outputs: OUT/SHAPE-nN-sS/{config.toml,trajectory.pctraj,diagnostics.csv,bed.json,sweep.json,wall_s}
#   Tabulate with: python3 validation/clump_convergence.py OUT
#   PANCOAT=path runs another build (e.g. a copy, so that rebuilding does not change a running study);
#   RAYS=n sweeps with n rays of each type per frame (default 6, the study's).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
if [[ $# -lt 1 ]]; then
  sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out="$1"
shapes="${2:-biconvex flat ellipse star}"
counts="${3:-7 10 13 19 30}"
seeds="${4:-1 2 3}"
duration="${5:-6}"
extra="${6:-}"
pancoat="${PANCOAT:-$root/target/release/pancoat}"
[[ -x "$pancoat" ]] || (cd "$root" && cargo build --release -p pancoat --locked)
mkdir -p "$out"
for seed in $seeds; do
  for shape in $shapes; do
    for count in $counts; do
      dir="$out/$shape-n$count-s$seed"
      [[ -f "$dir/sweep.json" ]] && continue
      mkdir -p "$dir"
      mkdir "$dir/.lock" 2>/dev/null || continue
      printf 'seed = %s\n[tablets]\nshape = "%s"\nspheres = %s\n[dem]\nduration_s = %s\n%b\n' \
        "$seed" "$shape" "$count" "$duration" "$extra" > "$dir/config.toml"
      start=$(date +%s.%N)
      "$pancoat" simulate "$dir/config.toml" --out "$dir" --quiet --force
      python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')" > "$dir/wall_s"
      "$pancoat" trajectory convert "$dir/trajectory.pctraj" "$dir/trajectory.csv" > /dev/null
      python3 "$here/bed_metrics.py" "$dir/trajectory.csv" --format csv --start 1.0 > "$dir/bed.json"
      rm "$dir/trajectory.csv"
      "$pancoat" sweep "$dir/trajectory.pctraj" --spray-angle 20:90:5 --rays "${RAYS:-6}" --out "$dir" --force \
        > "$dir/sweep.txt" 2> "$dir/sweep.log"
      rmdir "$dir/.lock"
      echo "clump_convergence.sh: $shape, $count spheres, seed $seed: $(cat "$dir/wall_s") s"
    done
  done
done
echo "clump_convergence.sh: done in $out"
