#!/bin/bash
# The production path at 16,000 tablets: `pancoat run bench/engine-16000/pan16k.toml --engine
# lammps --ranks 2` (export the deck, run LAMMPS on 2 MPI ranks, stream its dump into a .pctraj,
# coat, analyse, report), with the wall time and peak memory of the whole and the engine's own
# loop times and memory from its log.
# usage: bench/engine-16000/run.sh OUT [PANCOAT_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:?usage: run.sh OUT [PANCOAT_BINARY]}"
pancoat="${2:-$root/target/release/pancoat}"
mkdir -p "$out"
/usr/bin/time -v "$pancoat" run "$here/pan16k.toml" --engine lammps --ranks 2 --out "$out/run" --force \
    --quiet > "$out/run.log" 2> "$out/time.txt" || { tail -20 "$out/time.txt"; exit 1; }
grep -E "Elapsed|Maximum resident" "$out/time.txt"
log="$out/run/deck/out/log.lammps"
grep -E "Per MPI rank memory|Loop time" "$log" | sort | uniq -c | sort -rn | head -4
grep "PANCOAT_SETTLED" "$log"
python3 - "$out/run/results.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("dem_engine:", r["provenance"]["dem_engine"])
print("stage wall s:", r["provenance"]["stage_wall_s"])
print("tablets coated:", r["coating"]["tablets"], "frames:", r["coating"]["frames"])
PY
