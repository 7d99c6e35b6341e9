#!/usr/bin/env python3
"""Tabulate validation/quick_vs_study.sh: the quick preset against the study's stiffness on the
same settled bed, per shape. Bed metrics (bed_metrics.py, from t = 1 s) agree when their means
differ by at most two combined standard errors (std / sqrt(neff)); thickness ratios (pancoat
sweep, batch-means standard errors) likewise.

usage: quick_vs_study.py OUT        (prints a markdown table; exit 0 always)
"""
import json
import math
import pathlib
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def bed_rows(quick, study):
    rows = []
    for key, name in (("com_horizontal_mm", "bed COM horizontal (mm)"),
                      ("com_vertical_mm", "bed COM vertical (mm)"),
                      ("com_angle_deg", "bed COM angle (deg)"),
                      ("repose_angle_deg", "dynamic angle of repose (deg)")):
        a, b = quick.get(key), study.get(key)
        if a is None or b is None:
            rows.append((name, "-", "-", "-", "-", "missing"))
            continue
        sa = (quick[key + "_std"] or 0.0) / math.sqrt(quick[key + "_neff"] or 1.0)
        sb = (study[key + "_std"] or 0.0) / math.sqrt(study[key + "_neff"] or 1.0)
        d, se2 = a - b, 2.0 * math.hypot(sa, sb)
        rows.append((name, "%.2f +- %.2f" % (a, sa), "%.2f +- %.2f" % (b, sb), "%+.2f" % d,
                     "%.2f" % se2, "yes" if abs(d) <= se2 else "**no**"))
    return rows


def ratio_rows(quick, study):
    rows = []
    by_angle = {p["spray_angle_deg"]: p for p in study["points"]}
    for p in quick["points"]:
        q = by_angle.get(p["spray_angle_deg"])
        if q is None:
            continue
        a, sa = p["thickness_ratio"], p["thickness_ratio_stderr"]
        b, sb = q["thickness_ratio"], q["thickness_ratio_stderr"]
        if None in (a, sa, b, sb):
            rows.append(("thickness ratio at %g deg" % p["spray_angle_deg"], "-", "-", "-", "-",
                         "undefined"))
            continue
        d, se2 = a - b, 2.0 * math.hypot(sa, sb)
        rows.append(("thickness ratio at %g deg" % p["spray_angle_deg"], "%.3f +- %.3f" % (a, sa),
                     "%.3f +- %.3f" % (b, sb), "%+.3f" % d, "%.3f" % se2,
                     "yes" if abs(d) <= se2 else "**no**"))
    return rows


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = pathlib.Path(sys.argv[1])
    print("| shape | quantity | quick (E x 1e-3, dt 2.5e-5 s) | study (E 5 GPa, dt 1e-6 s) "
          "| difference | 2 SE | agree |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for quick_dir in sorted(out.glob("*-quick")):
        shape = quick_dir.name[:-len("-quick")]
        study_dir = out / (shape + "-study")
        if not (study_dir / "sweep.json").exists():
            print("| %s | (study run missing) | | | | | |" % shape)
            continue
        rows = bed_rows(load(quick_dir / "bed.json"), load(study_dir / "bed.json"))
        rows += ratio_rows(load(quick_dir / "sweep.json"), load(study_dir / "sweep.json"))
        for row in rows:
            print("| %s | %s |" % (shape, " | ".join(row)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
