#!/bin/bash
# Compare pancoat's bed with the LIGGGHTS anchor: bed centre of mass and dynamic angle of repose.
# usage: compare_liggghts.sh PANCOAT.csv LIGGGHTS.dump[.gz] [--start S] [--end S] [--dt DT]
#          [--pancoat-start S] [--pancoat-end S]   (override --start/--end for the CSV only)
#          [-- extra bed_metrics.py options applied to both]
#   defaults: --start 1.0 --end inf (both files' own time axes; LIGGGHTS time = step*dt)
#   PANCOAT.csv : time,tablet,x,y,z,qw,qx,qy,qz (axis +z, gravity -y)
#   LIGGGHTS    : per-sphere dump `id type mol x y z ...` (axis +x, gravity -z, dt default 1e-5),
#                 or a second pancoat CSV (two pancoat runs compared, e.g. exact and mesh walls)
# Criterion (per metric): agree if |mean_a - mean_b| <= 2*sqrt(std_a^2/neff_a + std_b^2/neff_b),
# i.e. the difference of the two time averages is within two combined standard errors, where
# std is the frame-to-frame sample std and neff the effective number of independent frames
# (autocorrelation-corrected, see bed_metrics.py).  The "band" column is the looser check
# |diff| <= 2*sqrt((std_a^2+std_b^2)/2): within the instantaneous fluctuation of the bed.
# Exit status: 0 if every metric agrees by the strict criterion, 1 otherwise, 2 on bad input.
# Needs numpy: PYTHON names the interpreter (default python3), e.g. a venv's.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 2 ]]; then
  sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
csv="$1"; dump="$2"; shift 2
start=1.0; end=inf; dt=1.0e-5; pstart=""; pend=""; extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --start) start="$2"; shift 2 ;;
    --end) end="$2"; shift 2 ;;
    --dt) dt="$2"; shift 2 ;;
    --pancoat-start) pstart="$2"; shift 2 ;;
    --pancoat-end) pend="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "compare_liggghts.sh: unknown option '$1' (use --start, --end, --dt, --pancoat-start, --pancoat-end, or -- for bed_metrics options)" >&2; exit 2 ;;
  esac
done
python="${PYTHON:-python3}"
if ! "$python" -c "import numpy" 2>/dev/null; then
  echo "compare_liggghts.sh: '$python' has no numpy: pip install numpy, or set PYTHON to a Python that has it (e.g. PYTHON=venv/bin/python)" >&2
  exit 2
fi
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
"$python" "$here/bed_metrics.py" "$csv" --format csv --start "${pstart:-$start}" --end "${pend:-$end}" ${extra[@]+"${extra[@]}"} > "$tmp/a.json"
"$python" "$here/bed_metrics.py" "$dump" --format auto --dt "$dt" --start "$start" --end "$end" ${extra[@]+"${extra[@]}"} > "$tmp/b.json"
"$python" - "$tmp/a.json" "$tmp/b.json" <<'EOF'
import json, math, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
print("pancoat : %s  (%d frames, t = %.3g..%.3g s)" % (a["source"], a["frames"], a["t_first_s"], a["t_last_s"]))
other = "LIGGGHTS" if ".dump" in b["source"] else "second"
print("%-8s: %s  (%d frames, t = %.3g..%.3g s)" % (other, b["source"], b["frames"], b["t_first_s"], b["t_last_s"]))
print("frame: horizontal +h = side where the wall rises (pancoat +x, LIGGGHTS +y)")
hdr = "%-18s %20s %20s %9s %9s %7s %6s" % ("metric", "pancoat mean+-std(neff)", other + " mean+-std(neff)",
                                           "diff", "2*SE", "agree", "band")
print(hdr); print("-" * len(hdr))
ok = True
for m in ("com_horizontal_mm", "com_vertical_mm", "com_angle_deg", "repose_angle_deg"):
    ma, sa, na = a[m], a[m + "_std"] or 0.0, a[m + "_neff"] or 1.0
    mb, sb, nb = b[m], b[m + "_std"] or 0.0, b[m + "_neff"] or 1.0
    if ma is None or mb is None:
        print("%-18s  missing in one input" % m); ok = False; continue
    d = ma - mb
    se2 = 2.0 * math.sqrt(sa * sa / na + sb * sb / nb)
    band = 2.0 * math.sqrt((sa * sa + sb * sb) / 2.0)
    agree = abs(d) <= se2
    ok &= agree
    print("%-18s %9.3f+-%5.3f(%4.1f) %9.3f+-%5.3f(%4.1f) %9.3f %9.3f %7s %6s" % (
        m, ma, sa, na, mb, sb, nb, d, se2, "yes" if agree else "NO", "yes" if abs(d) <= band else "no"))
print("verdict: %s" % ("all metrics agree within 2 combined standard errors" if ok else "DISAGREE on at least one metric"))
sys.exit(0 if ok else 1)
EOF
