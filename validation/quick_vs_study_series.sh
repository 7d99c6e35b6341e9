#!/bin/bash
# A series of quick-vs-study pairs, one seed after another, kept bed by bed.
# usage: quick_vs_study_series.sh SCRATCH SHAPE SEED [SEED ...]
#   For each SEED runs `quick_vs_study.sh SCRATCH SHAPE 3 1000 SEED` (the trajectories, about
#   20 MB a bed, stay in SCRATCH) and copies each bed's bed.json, sweep.json and late/sweep.json
#   (as sweep_late.json) into validation/quick_vs_study_beds/SHAPE-sSEED-{quick,study}/ (the
#   trajectory's path written relative to SCRATCH), then appends "SHAPE-sSEED SECONDS s" to
#   SCRATCH/done.txt.
#   A seed whose beds are already kept is skipped, so a stopped series goes on where it
#   stopped; a pair stopped half way is run again from its start; a seed that fails is
#   reported and the next one run (the exit status is then 1). QUICK_ONLY=1 runs and keeps
#   only the quick bed. Runs on one thread (RAYON_NUM_THREADS=1; two series side by side use
#   both cores of the 2-core machine), niced. PANCOAT=path runs another build.
#   Cost on the 2-core reference machine (2026-12-22, two series side by side): a flat pair
#   about 18.5 minutes of one core, a biconvex pair about 45.
#   Tabulate with: python3 validation/quick_vs_study.py validation/quick_vs_study_beds
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 3 ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
scratch="$(mkdir -p "$1" && cd "$1" && pwd)"; shape="$2"; shift 2
keep="$here/quick_vs_study_beds"
presets=(quick study)
[[ "${QUICK_ONLY:-0}" == 1 ]] && presets=(quick)
export RAYON_NUM_THREADS=1
failed=0
for seed in "$@"; do
  name="$shape-s$seed"
  last="$keep/$name-${presets[-1]}/sweep.json"
  [[ -e "$last" ]] && continue
  started="$(date +%s)"
  nice -n 5 "$here/quick_vs_study.sh" "$scratch" "$shape" 3 1000 "$seed" > "$scratch/$name.log" 2>&1 || {
    echo "quick_vs_study_series.sh: $name failed, see $scratch/$name.log" >&2
    failed=$((failed + 1))
    continue
  }
  for preset in "${presets[@]}"; do
    mkdir -p "$keep/$name-$preset"
    cp "$scratch/$name-$preset/sweep.json" "$keep/$name-$preset/"
    cp "$scratch/$name-$preset/late/sweep.json" "$keep/$name-$preset/sweep_late.json"
    sed "s|\"$scratch/|\"|" "$scratch/$name-$preset/bed.json" > "$keep/$name-$preset/bed.json"
  done
  echo "$name $(($(date +%s) - started)) s" >> "$scratch/done.txt"
done
(( failed == 0 ))
