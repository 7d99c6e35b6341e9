#!/bin/bash
# pancoat's side of validation/clump/run_liggghts.sh: the anchors' case (validation/anchor_pancoat.toml:
# 1000 flat tablets, pan 35.8 x 150 mm, 20 rpm, soft stiffness, dt 1e-5 s, 3 s, frames every 0.05 s)
# with pancoat's fitted clump of N spheres instead of the anchors' 7-sphere template, compared with
# the LIGGGHTS dump of the same clump by validation/compare_liggghts.sh (bed centre of mass and
# dynamic angle of repose, t = 1..3 s).
# usage: validation/clump/anchor_flat.sh OUT SPHERES LIGGGHTS_DUMP [PANCOAT_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
usage="usage: anchor_flat.sh OUT SPHERES LIGGGHTS_DUMP [PANCOAT_BINARY]"
out="${1:?$usage}"; spheres="${2:?$usage}"; dump="${3:?$usage}"
pancoat="${4:-$root/target/release/pancoat}"
mkdir -p "$out"
config="$out/anchor_flat_$spheres.toml"
sed "s#^clump_file = .*#spheres = $spheres#" "$root/validation/anchor_pancoat.toml" > "$config"
grep -q "^spheres = $spheres" "$config" || { echo "anchor_flat.sh: anchor_pancoat.toml not as expected" >&2; exit 1; }
/usr/bin/time -f "pancoat DEM: %e s wall" "$pancoat" simulate "$config" --out "$out" --quiet --force
"$pancoat" trajectory convert "$out/trajectory.pctraj" "$out/trajectory.csv" > /dev/null
"$root/validation/compare_liggghts.sh" "$out/trajectory.csv" "$dump"
