#!/bin/bash
# LIGGGHTS 3.8.0 on the baffled pan of validation/baffled/anchor_baffled.toml: the anchors'
# case (../shared/anchors/liggghts) with the pan mesh pancoat builds (4 straight baffles,
# 72 facets round) instead of the plain drum. Soft stiffness, settle then 3 s of dumps.
# usage: validation/baffled/run_liggghts.sh WORKDIR [PANCOAT_BINARY]   (WORKDIR outside the repository)
# writes WORKDIR/out/tablets_soft3s.dump.gz; ~15 min on one core.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="${1:?usage: run_liggghts.sh WORKDIR [PANCOAT_BINARY]}"
pancoat="${2:-$root/target/release/pancoat}"
anchors="$root/../shared/anchors"
mkdir -p "$work/out"
"$pancoat" pan build --length-mm 150 --segments 72 --baffles 4 --units m --out "$work/pan_pancoat.stl"
python3 "$here/stl_to_liggghts.py" "$work/pan_pancoat.stl" "$work/pan.stl"
cp "$anchors/common/tablet7.multisphere" "$work/"
sed 's#file ../common/drum_coarse.stl#file pan.stl#' "$anchors/liggghts/in.common" > "$work/in.common"
cp "$anchors/liggghts/in.rotate" "$here/in.settle" "$work/"
"$root/validation/liggghts_soft3s.sh" "$work"
