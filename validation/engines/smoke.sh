#!/bin/bash
# The engines' small case, as CI runs it: 100 tablets of the default study for 0.5 s of rotation
# through `pancoat run --engine lammps --ranks 2` and `pancoat run --engine liggghts` (the decks of
# `pancoat export`, run by Debian's lammps / liggghts with openmpi), then checks that every output
# exists, parses and names its engine, and that the bed turned the way pancoat's own does (its
# centre of mass on the rising +x side).
# usage: validation/engines/smoke.sh OUT [PANCOAT_BINARY]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:?usage: smoke.sh OUT [PANCOAT_BINARY]}"
pancoat="${2:-$root/target/release/pancoat}"
mkdir -p "$out"
for engine in lammps liggghts; do
  ranks=1; [[ $engine == lammps ]] && ranks=2
  start=$(date +%s)
  "$pancoat" run --engine "$engine" --ranks "$ranks" --tablets 100 --duration 0.5 \
      --out "$out/$engine" --force --quiet > "$out/$engine.log" 2>&1 || { tail -20 "$out/$engine.log"; exit 1; }
  echo "$engine on $ranks rank(s): $(( $(date +%s) - start )) s"
done
python3 - "$out" <<'PY'
import json, math, os, sys
out = sys.argv[1]
for engine in ["lammps", "liggghts"]:
    folder = os.path.join(out, engine)
    results = json.load(open(os.path.join(folder, "results.json")))
    coating = json.load(open(os.path.join(folder, "coating.json")))
    named = results["provenance"]["dem_engine"]
    assert named.startswith(engine), f"{engine}: results.json names {named!r}"
    assert os.path.getsize(os.path.join(folder, "report.html")) > 10000, f"{engine}: no report"
    assert engine in open(os.path.join(folder, "report.html")).read(), f"{engine}: report names no engine"
    setups = coating["setups"]
    assert len(setups) == 2 and all(math.isfinite(s["thickness_ratio"]) for s in setups)
    assert results["coating"]["tablets"] == 100, results["coating"]["tablets"]
    print(f"{engine}: {named}; thickness ratio at 30/60 deg "
          + " / ".join(f"{s['thickness_ratio']:.3f}" for s in setups))
PY
for engine in lammps liggghts; do
  "$pancoat" trajectory convert "$out/$engine/trajectory.pctraj" "$out/$engine/bed.csv" > /dev/null 2>&1
done
python3 - "$out" <<'PY'
import csv, math, os, sys
for engine in ["lammps", "liggghts"]:
    rows = list(csv.DictReader(open(os.path.join(sys.argv[1], engine, "bed.csv"))))
    last = max(float(r["time"]) for r in rows)
    xs = [float(r["x"]) for r in rows if float(r["time"]) > 0.5 * last]
    ys = [float(r["y"]) for r in rows if float(r["time"]) > 0.5 * last]
    angle = math.degrees(math.atan2(sum(xs) / len(xs), -sum(ys) / len(ys)))
    assert 10 < angle < 70, f"{engine}: the bed's centre of mass is at {angle:.1f} deg, not on the rising side"
    print(f"{engine}: bed centre of mass at {angle:.1f} deg from the bottom, towards +x (rising)")
PY
echo "smoke.sh: both engines ran, their outputs parse and name the engine"
