#!/usr/bin/env bash
# A 16,000-tablet LIGGGHTS dump through pancoat with bounded memory: a 6 s
# default-study trajectory is made (or TRAJECTORY.pctraj is taken), tiled into
# a per-sphere dump of 16 beds along the axis (make_dump.py), converted to a
# .pctraj one snapshot at a time and coated; wall time and peak memory of
# each step. Run from the repository root:
#
#     bench/dump-16000/run.sh [WORKDIR] [TRAJECTORY.pctraj]     # ~5 min
#
# Needs python3 with numpy and /usr/bin/time.
set -euo pipefail
work=${1:-$(mktemp -d)}
mkdir -p "$work"
cargo build --release --locked -p pancoat >&2
pancoat=target/release/pancoat
template=crates/trajectory/tests/fixtures/tablet7.multisphere
trajectory=${2:-}
if [[ -z "$trajectory" ]]; then
  "$pancoat" simulate --duration 6 --out "$work/sim" --quiet --force
  trajectory="$work/sim/trajectory.pctraj"
fi
"$pancoat" trajectory convert "$trajectory" "$work/bed.csv"
python3 bench/dump-16000/make_dump.py "$work/bed.csv" "$template" 16 0.150 "$work/d16k.dump.gz"
ls -l "$work/d16k.dump.gz"
/usr/bin/time -f "convert: wall %e s, peak memory %M kB" \
  "$pancoat" trajectory convert "$work/d16k.dump.gz" "$work/t16k.pctraj" \
  --template "$template" --timestep 1e-5 --shape flat --pan 0.0358,2.4,20
/usr/bin/time -f "coat: wall %e s, peak memory %M kB" \
  "$pancoat" coat "$work/t16k.pctraj" --spray-angle 30 --out "$work/coat" --force
