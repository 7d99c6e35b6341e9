#!/bin/bash
# LIGGGHTS 3.8.0 on the anchors' case (../shared/anchors/liggghts: 1000 flat tablets, drum
# R 35.8 x L 150 mm, 20 rpm, soft stiffness) with pancoat's fitted clump of N spheres for the
# flat tablet instead of the anchors' 7-sphere template; settle, then 3 s of dumps.
# usage: validation/clump/run_liggghts.sh WORKDIR SPHERES [PANCOAT_BINARY]   (WORKDIR outside the repository)
# writes WORKDIR/out/tablets_soft3s.dump.gz and WORKDIR/flat_N.multisphere (the template, also the
# one pancoat fits for `[tablets] spheres = N`); compare with validation/clump/anchor_flat.sh.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="${1:?usage: run_liggghts.sh WORKDIR SPHERES [PANCOAT_BINARY]}"
spheres="${2:?usage: run_liggghts.sh WORKDIR SPHERES [PANCOAT_BINARY]}"
pancoat="${3:-$root/target/release/pancoat}"
anchors="$root/../shared/anchors"
mkdir -p "$work/out"
template="flat_$spheres.multisphere"
"$pancoat" shapes export flat --clump --spheres "$spheres" --out "$work/$template"
python3 "$anchors/common/make_drum_stl.py" "$work/drum_coarse.stl" 0.0358 0.150 72 15 2 > /dev/null
sed 's#file ../common/drum_coarse.stl#file drum_coarse.stl#' "$anchors/liggghts/in.common" > "$work/in.common"
# The template, its sphere count and the largest sphere (the anchors' neighbour skin of 1 mm is kept).
sed -e "s#file ../common/tablet7.multisphere#file $template#" -e "s#nspheres 7#nspheres $spheres#" \
    "$anchors/liggghts/in.settle" > "$work/in.settle"
grep -q "nspheres $spheres" "$work/in.settle" || { echo "run_liggghts.sh: in.settle not as expected" >&2; exit 1; }
cp "$anchors/liggghts/in.rotate" "$work/"
"$root/validation/liggghts_soft3s.sh" "$work"
