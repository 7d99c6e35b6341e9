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
"$pancoat" pan build --segments 72 --baffles 4 --units m --out "$work/pan_pancoat.stl"
python3 "$here/stl_to_liggghts.py" "$work/pan_pancoat.stl" "$work/pan.stl"
cp "$anchors/common/tablet7.multisphere" "$work/"
sed 's#file ../common/drum_coarse.stl#file pan.stl#' "$anchors/liggghts/in.common" > "$work/in.common"
cp "$anchors/liggghts/in.rotate" "$here/in.settle" "$work/"
cd "$work"
T() { /usr/bin/time -f "TIME wall=%e user=%U sys=%S" -o "$1" "${@:2}"; }
T out/time.settle liggghts -in in.settle -log out/log.settle > out/screen.settle 2>&1
T out/time.soft3s liggghts -in in.rotate -log out/log.soft3s -var E1 5.0e6 -var E2 2.1e8 -var dt 1.0e-5 \
   -var nwarm 0 -var nmeas 300000 -var dumpevery 5000 -var tag soft3s > out/screen.soft3s 2>&1
gzip -f out/tablets_soft3s.dump
cat out/time.settle out/time.soft3s
