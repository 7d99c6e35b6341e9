#!/usr/bin/env bash
# Runs pancoat's fuzz targets, each for SECONDS, keeping their corpora.
# usage: fuzz/run.sh SECONDS [TARGET ...]   (targets: config pctraj dump csv mesh; default all)
#   JOBS=2 fuzz/run.sh 600   runs two targets at a time (one per core).
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
# Corpora grow in fuzz/corpus/TARGET (seeded from tests/bad-input and from
# valid files); a crash leaves its input in fuzz/artifacts/TARGET: add it to
# tests/bad-input with its expected error once fixed. Prints, per target, the
# executions run and whether anything was found.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
seconds="${1:?usage: fuzz/run.sh SECONDS [TARGET ...]}"
shift
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(config pctraj dump csv mesh); fi
cd "$here"
cargo +nightly fuzz build -O

seed() {
  local target=$1 dir="$here/corpus/$1"
  mkdir -p "$dir"
  case $target in
    config) for f in "$root"/tests/bad-input/config/*.toml "$root"/crates/pancoat/tests/configs/good/*.toml "$root"/studies/*.toml; do
              cp "$f" "$dir/$(basename "$(dirname "$f")")-$(basename "$f")"
            done ;;
    csv) cp "$root"/tests/bad-input/csv/*.csv "$dir"/ ;;
    dump) cp "$root"/tests/bad-input/dump/*.dump "$dir"/ ;;
    mesh) cp "$root"/tests/bad-input/mesh/* "$dir"/
          "$root"/target/release/pancoat shapes export flat --format stl --out "$dir/flat.stl" 2>/dev/null || true
          "$root"/target/release/pancoat shapes export star --format obj --out "$dir/star.obj" 2>/dev/null || true ;;
    pctraj) if [[ -x "$root/target/release/pancoat" ]]; then
              printf 'time,tablet,x,y,z,qw,qx,qy,qz\n0,0,0,-0.02,0,1,0,0,0\n0,1,0.01,-0.02,0,1,0,0,0\n0.05,0,0,-0.02,0,1,0,0,0\n0.05,1,0.01,-0.02,0,1,0,0,0\n' > "$dir/seed.csv"
              "$root/target/release/pancoat" trajectory convert "$dir/seed.csv" "$dir/seed.pctraj" --shape flat 2>/dev/null || true
              rm -f "$dir/seed.csv"
            fi ;;
  esac
}

run_one() {
  local target=$1 log="$here/artifacts/$1.log"
  mkdir -p "$here/artifacts/$target"
  seed "$target"
  cargo +nightly fuzz run -O "$target" "$here/corpus/$target" -- \
    -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=65536 -timeout=20 -print_final_stats=1 \
    -artifact_prefix="$here/artifacts/$target/" >"$log" 2>&1 || true
  local runs found
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)
  found=$(ls "$here/artifacts/$target" | grep -c . || true)
  echo "$target: ${runs:-?} executions in ${seconds} s, corpus $(ls "$here/corpus/$target" | wc -l) inputs, findings: $found"
}
export -f run_one seed
export here root seconds
printf '%s\n' "${targets[@]}" | xargs -P "${JOBS:-1}" -I{} bash -c 'run_one {}'
