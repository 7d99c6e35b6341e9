#!/bin/bash
# The anchor case (validation/anchor_pancoat.toml: 1000 flat tablets as the anchors' 7-sphere
# clump, pan 35.8 x 150 mm at 20 rpm, soft stiffness, dt 1e-5 s, 3 s, frames every 0.05 s) through
# pancoat's own DEM and through the decks of `pancoat export` on LAMMPS and LIGGGHTS, on 1 and 2
# MPI ranks, then each pair compared: bed centre of mass and dynamic angle of repose
# (validation/compare_liggghts.sh on the two trajectories, t = 1..3 s) and the thickness ratios at
# 30 and 60 degrees (validation/engines/compare_ratios.py), each within two combined standard
# errors. About 2.5 hours on a 2-core machine, one run at a time.
# usage: validation/engines/anchor_engines.sh OUT [PANCOAT_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:?usage: anchor_engines.sh OUT [PANCOAT_BINARY]}"
pancoat="${2:-$root/target/release/pancoat}"
config="$root/validation/anchor_pancoat.toml"
mkdir -p "$out"
source "$root/validation/run_case.sh"
run() { run_case "$pancoat" "$config" "$out" "$@"; }  # NAME ARGS...
RAYON_NUM_THREADS=1 run builtin
run lammps-np1 --engine lammps --ranks 1
run lammps-np2 --engine lammps --ranks 2
run liggghts-np1 --engine liggghts --ranks 1
run liggghts-np2 --engine liggghts --ranks 2
status=0
for pair in "lammps-np1 builtin" "liggghts-np1 builtin" "lammps-np1 liggghts-np1" \
            "lammps-np1 lammps-np2" "liggghts-np1 liggghts-np2"; do
  set -- $pair
  echo "== $1 against $2"
  "$root/validation/compare_liggghts.sh" "$out/$1/trajectory.csv" "$out/$2/trajectory.csv" | tail -6 || status=1
  python3 "$here/compare_ratios.py" "$out/$1" "$out/$2" || status=1
done
for name in builtin lammps-np1 lammps-np2 liggghts-np1 liggghts-np2; do
  echo "$name: $(cat "$out/$name.time")"
done
exit $status
