#!/bin/bash
# The roofline of pancoat's DEM step (docs/performance.md, "Roofline"), in one invocation:
#  1. the machine: peak.sh (FMA rate, square roots and divisions, read bandwidth of one core);
#  2. where one thread's time goes, pass by pass: `perf record -e cpu-clock` of bench_pan's
#     timed steps on the anchors' bed at the study's stiffness, split by passes.py;
#  3. what the same steps execute, counted (deterministic, not timed): callgrind's
#     instructions, L1 data misses and mispredicted branches inside `run_steps`, per
#     sphere-step (bench_pan runs STEPS warm-up steps, then STEPS timed: the same 2 x STEPS
#     steps from the same bed in both).
# usage: bench/roofline/run.sh [WORKDIR]      (about 20 minutes; an otherwise idle machine)
#   env: STEPS (default 10000, as bench/dem-vs-liggghts: the carried-over bed has settled at
#   the study's stiffness by then; its first 2000 steps hold half the contacts of the later ones)
# Needs perf, valgrind (apt-get install linux-perf valgrind) and gcc.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="${1:-$(mktemp -d)}"
steps="${STEPS:-10000}"
mkdir -p "$work"
for tool in perf valgrind gcc; do
  command -v "$tool" >/dev/null || { echo "run.sh: $tool not found (apt-get install linux-perf valgrind gcc)" >&2; exit 2; }
done
"$here/peak.sh"
(cd "$root" && cargo build --release --locked -p pancoat-dem --example bench_pan >&2)
bench="$work/bench_pan"
cp "$root/target/release/examples/bench_pan" "$bench"
case_flags=(--stiffness 1 --dt 1e-6 --repeats 1 --threads 1 --state "$work/anchor.json")
RAYON_NUM_THREADS=1 "$bench" "${case_flags[@]}" --steps 2000 >&2
RAYON_NUM_THREADS=1 perf record -q -e cpu-clock -F 4000 -o "$work/perf.data" \
  "$bench" "${case_flags[@]}" --steps "$steps" | tee "$work/timed.txt"
python3 "$here/passes.py" "$work/perf.data" "$bench"
RAYON_NUM_THREADS=1 valgrind -q --tool=callgrind --cache-sim=yes --branch-sim=yes \
  --callgrind-out-file="$work/callgrind.out" \
  --toggle-collect='pancoat_dem::run::simulation::Simulation::run_steps' \
  "$bench" "${case_flags[@]}" --steps "$steps" > "$work/counted.txt" 2> "$work/counted.log"
# bench_pan names the bed's sphere count on its standard error ("..., 7000 spheres, ...").
spheres="$(grep -o '[0-9]* spheres' "$work/counted.log" | head -1 | cut -d' ' -f1)"
callgrind_annotate "$work/callgrind.out" 2>/dev/null | awk -v steps="$((2 * steps))" -v spheres="$spheres" '
  /^Events shown:/ { for (k = 3; k <= NF; k++) name[k - 2] = $k }
  /PROGRAM TOTALS/ && !done {
    n = 0; for (k = 1; k <= NF; k++) if ($k ~ /^[0-9,]+$/) { gsub(",", "", $k); value[++n] = $k }
    for (k = 1; k <= n; k++) total[name[k]] = value[k]; done = 1 }
  END {
    spheres = spheres * steps
    printf "instructions_per_sphere_step=%.0f\n", total["Ir"] / spheres
    printf "l1_read_misses_per_sphere_step=%.2f l1_write_misses_per_sphere_step=%.2f\n", total["D1mr"] / spheres, total["D1mw"] / spheres
    printf "mispredicted_branches_per_sphere_step=%.3f (conditional %.3f, indirect %.3f)\n", (total["Bcm"] + total["Bim"]) / spheres, total["Bcm"] / spheres, total["Bim"] / spheres
  }'
