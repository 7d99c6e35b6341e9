#!/bin/bash
# pancoat's DEM against LIGGGHTS 3.8 and LAMMPS (29 Sep 2021) on the same case, same machine,
# one invocation.
# usage: bench/dem-vs-liggghts/run.sh [WORKDIR]      (from the repository root or anywhere)
#   env: STEPS (measured steps per run, default 10000), REPEATS (runs per code and thread
#   count, default 3; medians are reported), RANKS (MPI rank counts, default "1 2")
# The case (../shared/anchors): 1000 flat tablets as the 7-sphere clump tablet7.multisphere,
# drum R 35.8 mm x L 150 mm at 20 rpm, E 5 GPa / 210 GPa, nu 0.3, e 0.74, mu 0.74, dt 1e-6 s,
# from a settled rotating bed; and the same with 7000 loose spheres (liggghts_spheres).
# LIGGGHTS (`fix multisphere`): soft settle, stiffness ramp (the anchors' run.sh), then per rank
# count REPEATS x (5000 warm-up steps + STEPS timed; `Loop time`), 2 ranks as
# `processors 2 1 1` (split along the drum's axis) and `mpirun -np 2`.
# LAMMPS (`fix rigid/small`, the anchors' lammps/): settle, ramp, then the same timed runs on
# 1 and 2 ranks. pancoat: crates/dem/examples/bench_pan (fill and settle at the quick preset,
# carried over to the study's stiffness, warm-up, REPEATS x STEPS timed, 1 and 2 threads).
# Prints wall s, CPU s, sphere-steps/s, mean contacts, the ratio to LIGGGHTS on one rank and
# to the best other code on as many cores; the last line is `ratio_1thread=X
# ratio_2threads=Y` (tablets: one thread over LIGGGHTS on one rank, two threads over the best
# of LIGGGHTS and LAMMPS on one or two ranks).
# About 25 minutes on the 2-core reference machine.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
anchors="$root/../shared/anchors"
work="${1:-$(mktemp -d)}"
steps="${STEPS:-10000}"
repeats="${REPEATS:-3}"
[[ -d "$anchors" ]] || { echo "run.sh: $anchors not found (the shared/ folder beside the repository)" >&2; exit 2; }
missing=()
command -v liggghts >/dev/null 2>&1 || missing+=(liggghts)
command -v lmp >/dev/null 2>&1 || missing+=(lammps)
command -v mpirun >/dev/null 2>&1 || missing+=(openmpi-bin)
if ((${#missing[@]})); then
  apt-get update >/dev/null && apt-get install -y "${missing[@]}" >/dev/null
fi
(cd "$root" && cargo build --release --locked -p pancoat-dem --example bench_pan >&2)
mkdir -p "$work"
rm -rf "$work/anchors"; cp -r "$anchors" "$work/anchors"; chmod -R u+w "$work/anchors"
results="$work/results.txt"; : > "$results"
ranks="${RANKS:-1 2}"
mpi=(mpirun --oversubscribe)
[[ $(id -u) == 0 ]] && mpi+=(--allow-run-as-root)

# One timed run of `lmp` or `liggghts` on NP ranks in the current folder; TAG names its files.
timed_run() {
  local np="$1" tag="$2"; shift 2
  /usr/bin/time -f "TIME wall=%e user=%U sys=%S" -o "out/time.$tag" \
    "${mpi[@]}" -np "$np" "$@" -log "out/log.$tag" -var tag "$tag" -var nwarm 5000 \
    -var nmeas "$steps" > "out/screen.$tag" 2>&1 \
    || { echo "run.sh: $* on $np ranks failed; see $PWD/out/screen.$tag" >&2; exit 1; }
  echo "out/log.$tag:out/time.$tag"
}

# LIGGGHTS: the case folder's run.sh settles and ramps, then timed repeats per rank count
# (2 ranks split the drum along its axis, x).
liggghts_case() {
  local case="$1" dir="$work/anchors/$2"
  (cd "$dir" && ./run.sh settle >&2 && NWARM=0 NMEAS=1000 ./run.sh real >&2)
  sed 's/^read_restart/processors 2 1 1\nread_restart/' "$dir/in.rotate" > "$dir/in.rotate_np2"
  for np in $ranks; do
    local input=in.rotate logs=()
    [[ $np == 2 ]] && input=in.rotate_np2
    for k in $(seq 1 "$repeats"); do
      logs+=("$(cd "$dir" && timed_run "$np" "np${np}_$k" liggghts -in "$input" \
        -var restart out/after_rampB.restart)")
    done
    (cd "$dir" && python3 "$here/parse_engine.py" liggghts "$case" "${logs[@]}") >> "$results"
  done
}
# LAMMPS: the anchors' lammps/run.sh settles and ramps; in.rotate reads out/ramped.restart.
lammps_case() {
  local dir="$work/anchors/lammps"
  (cd "$dir" && ./run.sh settle >&2 && ./run.sh ramp >&2)
  for np in $ranks; do
    local logs=()
    for k in $(seq 1 "$repeats"); do
      logs+=("$(cd "$dir" && timed_run "$np" "np${np}_$k" lmp -in in.rotate)")
    done
    (cd "$dir" && python3 "$here/parse_engine.py" lammps tablets "${logs[@]}") >> "$results"
  done
}
liggghts_case tablets liggghts
liggghts_case spheres liggghts_spheres
lammps_case

"$root/target/release/examples/bench_pan" --steps "$steps" --repeats "$repeats" --dt 1e-6 --stiffness 1 >> "$results"
"$root/target/release/examples/bench_pan" --steps "$steps" --repeats "$repeats" --dt 1e-6 --stiffness 1 --spheres >> "$results"
python3 "$here/report.py" "$results"
