#!/bin/bash
# A pan mesh as LIGGGHTS cases give it (a soup: open baffle shells, ends wound alike, facets
# unshared) against the same pan closed: the bed and the thickness ratios.
# usage: soup_pan.sh OUT [SEEDS] [DURATION_S] [SHAPE]
#   Builds the default pan with 4 baffles (`pancoat pan build --baffles 4`), makes its soup
#   (make_soup.py), and for every seed (default "1 2 3") fills, settles and rotates 1000 tablets
#   (SHAPE, default flat, its default clump) for DURATION_S (default 3) at the quick preset in
#   each pan, converts the trajectory for bed_metrics.py (from t = 1 s) and coats it at 30 and
#   60 degrees. A case whose sweep.json exists is skipped.
#   Outputs: OUT/{closed,soup}.stl, OUT/{closed,soup}-sSEED/{config.toml,trajectory.pctraj,bed.json,sweep.json}
#   Tabulate with: python3 validation/soup/soup_pan.py OUT
#   PANCOAT=path runs another build.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
if [[ $# -lt 1 ]]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
out="$(mkdir -p "$1" && cd "$1" && pwd)"; seeds="${2:-1 2 3}"; duration="${3:-3}"; shape="${4:-flat}"
pancoat="${PANCOAT:-$root/target/release/pancoat}"
[[ -x "$pancoat" ]] || (cd "$root" && cargo build --release -p pancoat --locked)
[[ -f "$out/closed.stl" ]] || "$pancoat" pan build --baffles 4 --out "$out/closed.stl"
[[ -f "$out/soup.stl" ]] || python3 "$here/make_soup.py" "$out/closed.stl" "$out/soup.stl" 35.8 200
for seed in $seeds; do
  for pan in closed soup; do
    dir="$out/$pan-s$seed"
    [[ -f "$dir/sweep.json" ]] && continue
    mkdir -p "$dir"
    printf 'seed = %s\n[tablets]\nshape = "%s"\n[pan]\nmesh_file = "%s"\n[dem]\nduration_s = %s\n' \
      "$seed" "$shape" "$out/$pan.stl" "$duration" > "$dir/config.toml"
    "$pancoat" simulate "$dir/config.toml" --out "$dir" --quiet --force
    "$pancoat" trajectory convert "$dir/trajectory.pctraj" "$dir/trajectory.csv" > /dev/null
    python3 "$root/validation/bed_metrics.py" "$dir/trajectory.csv" --format csv --start 1.0 > "$dir/bed.json"
    rm "$dir/trajectory.csv"
    "$pancoat" sweep "$dir/trajectory.pctraj" --spray-angle 30 --spray-angle 60 --out "$dir" --force \
      > "$dir/sweep.txt" 2> "$dir/sweep.log"
    echo "soup_pan.sh: $pan, seed $seed done"
  done
done
echo "soup_pan.sh: done in $out"
