# One `pancoat run` of a validation case, shared (sourced) by validation/engines/anchor_engines.sh
# and validation/clump/anchor_shape.sh: CONFIG run into OUT/NAME with ARGS (skipped when that run
# has finished, so a script run again redoes only what is missing), timed into OUT/NAME.time,
# logged to OUT/NAME.log, its trajectory converted to OUT/NAME/trajectory.csv.
# usage: source validation/run_case.sh; run_case PANCOAT CONFIG OUT NAME [ARGS...]
run_case() {
  local pancoat="$1" config="$2" out="$3" name="$4"
  shift 4
  [[ -f "$out/$name/results.json" ]] && return
  /usr/bin/time -f "%e s wall, %U s user, %M kB peak" -o "$out/$name.time" \
    "$pancoat" run "$config" "$@" --out "$out/$name" --quiet --force > "$out/$name.log" 2>&1
  "$pancoat" trajectory convert "$out/$name/trajectory.pctraj" "$out/$name/trajectory.csv" > /dev/null
}
