#!/bin/bash
# pancoat's DEM with mesh walls beside the exact cylinder, same bed, same machine, one invocation.
# usage: bench/mesh-walls/run.sh [WORKDIR]
#   env: STEPS (timed steps per run, default 4000), REPEATS (default 3; medians), THREADS (default 1,2),
#        DT (default 2.5e-5, the quick preset's) and STIFFNESS (default 1e-3, the quick preset's)
# The case: the study's 1000 flat tablets (anchor 7-sphere clump) in the 35.8 x 150 mm pan at
# 20 rpm, filled and settled once per wall model (crates/dem/examples/bench_pan), then timed
# while rotating: the exact cylinder; the same cylinder as a mesh of 72, 128 and 256 facets
# round; 128 facets with 4 straight baffles (8 mm high, 2 mm thick). Prints one line per run
# and a table with each model's cost against the exact walls; the last line is
# `mesh128_over_exact_1thread=X baffled_over_exact_1thread=Y` (time ratios).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="${1:-$(mktemp -d)}"
steps="${STEPS:-4000}"; repeats="${REPEATS:-3}"; threads="${THREADS:-1,2}"
dt="${DT:-2.5e-5}"; stiffness="${STIFFNESS:-1e-3}"
(cd "$root" && cargo build --release --locked -p pancoat-dem --example bench_pan >&2)
mkdir -p "$work"; results="$work/results.txt"; : > "$results"
bench() { "$root/target/release/examples/bench_pan" --steps "$steps" --repeats "$repeats" \
  --threads "$threads" --dt "$dt" --stiffness "$stiffness" "$@" >> "$results"; }
bench --walls exact
for segments in 72 128 256; do bench --walls mesh --segments "$segments"; done
bench --baffles 4 --segments 128
python3 - "$results" <<'PY'
import sys
rows = []
for line in open(sys.argv[1]):
    words = line.split()
    if words and words[0] == "pancoat":
        rows.append(dict(w.split("=", 1) for w in words[1:]))
exact = {r["threads"]: float(r["wall_s"]) for r in rows if r["walls"] == "exact"}
print("| walls | threads | wall s | sphere-steps/s | contacts | time / exact walls |")
print("| --- | --- | --- | --- | --- | --- |")
ratio = {}
for r in rows:
    t = float(r["wall_s"]) / exact[r["threads"]]
    ratio[(r["walls"], r["threads"])] = t
    print("| %s | %s | %s | %.3e | %s | %.2f |" % (r["walls"], r["threads"], r["wall_s"],
          float(r["sphere_steps_per_s"]), r["contacts"], t))
print("mesh128_over_exact_1thread=%.2f baffled_over_exact_1thread=%.2f" % (
    ratio.get(("mesh128", "1"), float("nan")), ratio.get(("mesh128+4baffles", "1"), float("nan"))))
PY
