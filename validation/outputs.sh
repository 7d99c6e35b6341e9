#!/bin/bash
# Writes the outputs of every pancoat command on fixed cases, to compare two builds
# file by file (validation/compare_outputs.py): before and after a refactor.
# usage: validation/outputs.sh PANCOAT OUT LIGGGHTS_DUMP [TEMPLATE]
#   PANCOAT        the binary to run (e.g. a copy of target/release/pancoat)
#   OUT            folder to write (emptied first)
#   LIGGGHTS_DUMP  a per-sphere dump of the anchors' tablet case (../shared/anchors/liggghts)
#   TEMPLATE       its clump template (default ../shared/anchors/common/tablet7.multisphere)
# Runs: the default study (`run`), `coat` of the dump, `sweep` of the run's trajectory,
# `reproduce` of two shapes for 0.5 s, `simulate` of 100 tablets, `shapes`, `config`,
# `trajectory info`, a `design` of two points and a `run` in a pan with 4 baffles; about
# 5 minutes on 2 cores.
set -u
bin=$1; out=$2; dump=$3
template=${4:-../shared/anchors/common/tablet7.multisphere}
rm -rf "$out"; mkdir -p "$out"
"$bin" run --out "$out/run" --quiet > "$out/run.stdout" 2> "$out/run.stderr"
"$bin" coat "$dump" --template "$template" --timestep 1e-5 --pan-axis x --gravity -z \
  --pan 0.0358,0.15,20 --out "$out/coat" > "$out/coat.stdout" 2> "$out/coat.stderr"
"$bin" sweep "$out/run/trajectory.pctraj" --spray-angle 20:70:10 --out "$out/sweep" \
  > "$out/sweep.stdout" 2> "$out/sweep.stderr"
"$bin" reproduce --out "$out/repro" --shape star --shape flat --duration 0.5 --quiet \
  > "$out/repro.stdout" 2> "$out/repro.stderr"
"$bin" simulate --tablets 100 --duration 0.3 --out "$out/sim" --quiet > "$out/sim.stdout" 2> "$out/sim.stderr"
"$bin" shapes > "$out/shapes.txt"; "$bin" shapes --json > "$out/shapes.json"
"$bin" config --print-default > "$out/config.toml"
"$bin" trajectory info "$out/sim/trajectory.pctraj" > "$out/info.txt" 2>&1
"$bin" design --out "$out/design" --speeds 20 --tablets 100 --shapes flat,star --duration 0.3 \
  --spray-angle 20:70:25 --quiet > "$out/design.stdout" 2> "$out/design.stderr"
printf 'seed = 2\n[tablets]\nshape = "flat"\ncount = 150\n[pan]\nbaffles = 4\nmesh_segments = 48\n[dem]\nduration_s = 0.3\n' \
  > "$out/baffled.toml"
"$bin" run "$out/baffled.toml" --out "$out/baffled" --quiet > "$out/baffled.stdout" 2> "$out/baffled.stderr"
echo "wrote $out"
