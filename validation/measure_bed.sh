# The measurements of one rotated bed, shared (sourced) by validation/quick_vs_study.sh and
# validation/stiffness_between.sh: DIR/trajectory.pctraj converted to DIR/trajectory.csv, its
# bed metrics from t = START into DIR/bed.json (bed_metrics.py), and its thickness ratios at 30
# and 60 degrees twice: over all frames (DIR/sweep.json) and over the frames from t = START
# (DIR/late/sweep.json; the CSV without the earlier frames, swept with --shape SHAPE in the
# default pan, which is the runs').
# usage: source validation/measure_bed.sh; measure_bed PANCOAT DIR SHAPE START
measure_bed() {
  local pancoat="$1" dir="$2" shape="$3" start="$4"
  local here
  here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
  "$pancoat" trajectory convert "$dir/trajectory.pctraj" "$dir/trajectory.csv"
  python3 "$here/bed_metrics.py" "$dir/trajectory.csv" --format csv --start "$start" > "$dir/bed.json"
  "$pancoat" sweep "$dir/trajectory.pctraj" --spray-angle 30 --spray-angle 60 --out "$dir" --force > "$dir/sweep.txt"
  awk -F, -v start="$start" 'NR == 1 || $1 + 0 >= start - 1e-9' "$dir/trajectory.csv" > "$dir/late.csv"
  mkdir -p "$dir/late"
  "$pancoat" sweep "$dir/late.csv" --shape "$shape" --spray-angle 30 --spray-angle 60 --out "$dir/late" --force > "$dir/late/sweep.txt" 2>&1
  rm -f "$dir/late.csv"
}
