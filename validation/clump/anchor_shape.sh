#!/bin/bash
# The anchor case (validation/anchor_pancoat.toml: pan 35.8 x 150 mm at 20 rpm, 1000 tablets, soft
# stiffness, dt 1e-5 s, 3 s, frames every 0.05 s) with another built-in tablet and its default clump
# (`pancoat shapes`: the converged count), through pancoat's own DEM on one thread and through the
# LIGGGHTS deck of `pancoat run --engine liggghts` on one rank; then the bed's centre of mass and
# dynamic angle of repose (validation/compare_liggghts.sh, t = 1..3 s) and the thickness ratios at
# 30 and 60 degrees (validation/engines/compare_ratios.py), each within two combined standard errors.
# A finished run is kept: run the script again to redo only what is missing.
# usage: validation/clump/anchor_shape.sh OUT SHAPE [PANCOAT_BINARY]   (SHAPE: biconvex|flat|ellipse|star)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
usage="usage: anchor_shape.sh OUT SHAPE [PANCOAT_BINARY]"
out="${1:?$usage}"; shape="${2:?$usage}"
pancoat="${3:-$root/target/release/pancoat}"
mkdir -p "$out"
config="$out/anchor_$shape.toml"
# The anchors' case with the shape swapped and the clump file dropped (the shape's default count).
sed -e "s#^shape = .*#shape = \"$shape\"#" -e "/^clump_file = /d" "$root/validation/anchor_pancoat.toml" > "$config"
grep -q "^shape = \"$shape\"" "$config" || { echo "anchor_shape.sh: anchor_pancoat.toml not as expected" >&2; exit 1; }
source "$root/validation/run_case.sh"
run() { run_case "$pancoat" "$config" "$out" "$@"; }  # NAME ARGS...
RAYON_NUM_THREADS=1 run builtin
run liggghts-np1 --engine liggghts --ranks 1
status=0
"$root/validation/compare_liggghts.sh" "$out/liggghts-np1/trajectory.csv" "$out/builtin/trajectory.csv" || status=1
python3 "$root/validation/engines/compare_ratios.py" "$out/liggghts-np1" "$out/builtin" || status=1
for name in builtin liggghts-np1; do echo "$name: $(cat "$out/$name.time")"; done
exit $status
