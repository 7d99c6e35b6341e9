#!/bin/bash
# The sample-ratio claims of a `pancoat reproduce --replicas N` run judged with more rays.
# usage: reproduce_rays.sh REPRODUCTION SWEEPS [RAYS]
#   For every REPRODUCTION/SHAPE/replica-K/trajectory.pctraj, sweeps it at 30 and 60 degrees
#   with RAYS rays of each type per frame (default 6000; the study used 6) into
#   SWEEPS/SHAPE-replica-K/ (sweep.json, sweep.csv, sweep.log, rays.txt), skipping replicas
#   already swept at that ray count, then prints validation/replica_rays.py's table (each replica's relative
#   difference of the normalised sample ratio from the thickness ratio, their mean, the
#   standard error from the replicas' scatter, and "within 5 %" on two standard errors, as
#   pancoat reproduce judges). Runs on one thread (RAYON_NUM_THREADS=1), niced; PANCOAT=path
#   runs another build.
#   Cost on the 2-core reference machine (one thread): a 3-s bed of 241 frames 5.4 s at 60 rays,
#   5.6 s at 600, 10.9 s at 6000 (the image method's ratio at 400 pixels is most of it).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 2 ]]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
reproduction="$1"; sweeps="$2"; rays="${3:-6000}"
pancoat="${PANCOAT:-$here/../target/release/pancoat}"
export RAYON_NUM_THREADS=1
mkdir -p "$sweeps"
found=0
for trajectory in "$reproduction"/*/replica-*/trajectory.pctraj; do
  [[ -e "$trajectory" ]] || continue
  found=$((found + 1))
  replica_dir="$(dirname "$trajectory")"
  shape="$(basename "$(dirname "$replica_dir")")"
  out="$sweeps/$shape-$(basename "$replica_dir")"
  # sweep.json does not say its ray count: rays.txt beside it does.
  if [[ -e "$out/sweep.json" && "$(cat "$out/rays.txt" 2>/dev/null)" == "$rays" ]]; then
    continue
  fi
  mkdir -p "$out" && rm -f "$out/rays.txt"
  nice -n 5 "$pancoat" sweep "$trajectory" --spray-angle 30 --spray-angle 60 \
    --rays "$rays" --out "$out" --force > "$out/sweep.log" 2>&1 || {
    echo "reproduce_rays.sh: the sweep of $trajectory failed, see $out/sweep.log" >&2
    exit 1
  }
  echo "$rays" > "$out/rays.txt"
done
if [[ $found == 0 ]]; then
  echo "reproduce_rays.sh: no REPRODUCTION/SHAPE/replica-K/trajectory.pctraj under $reproduction (run pancoat reproduce --replicas N first)" >&2
  exit 1
fi
python3 "$here/replica_rays.py" "$sweeps"
