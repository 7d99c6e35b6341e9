#!/bin/bash
# The anchors' two soft LIGGGHTS stages in a prepared work folder (in.settle, in.rotate and
# in.common there): settle (in.settle), then 3 s of rotation dumped every 0.05 s (E 5e6 / 2.1e8,
# dt 1e-5). Shared by validation/baffled/run_liggghts.sh and validation/clump/run_liggghts.sh.
# usage: liggghts_soft3s.sh WORKDIR   -> WORKDIR/out/tablets_soft3s.dump.gz, out/time.*
set -euo pipefail
cd "${1:?usage: liggghts_soft3s.sh WORKDIR}"
mkdir -p out
T() { /usr/bin/time -f "TIME wall=%e user=%U sys=%S" -o "$1" "${@:2}"; }
T out/time.settle liggghts -in in.settle -log out/log.settle > out/screen.settle 2>&1
T out/time.soft3s liggghts -in in.rotate -log out/log.soft3s -var E1 5.0e6 -var E2 2.1e8 -var dt 1.0e-5 \
   -var nwarm 0 -var nmeas 300000 -var dumpevery 5000 -var tag soft3s > out/screen.soft3s 2>&1
gzip -f out/tablets_soft3s.dump
cat out/time.settle out/time.soft3s
