#!/usr/bin/env python3
"""Tabulate validation/quick_vs_study.sh: the quick preset against the study's stiffness on the
same settled bed, per shape. Bed metrics (bed_metrics.py, from t = 1 s) agree when their means
differ by at most two combined standard errors (std / sqrt(neff)); thickness ratios (pancoat
sweep, batch-means standard errors) likewise.

With several seeds (quick_vs_study.sh ... SEED: folders SHAPE-sSEED-{quick,study}), each pair of
beds is a replica: per shape and quantity, the mean paired difference (quick - study) over the seeds
with its standard error combining the pairs' scatter with each pair's own error (DerSimonian-Laird,
as crates/coating/src/replicas.rs; written here again in Python).

With quick beds that have no study bed (quick_vs_study.sh with QUICK_ONLY=1), every quick bed
of a shape is also set against every study bed of it, unpaired: the mean over the quick beds
minus the mean over the study beds, each mean with its combined standard error, the two added
in quadrature. A quick bed costs about a sixth of a study bed (filling and settling included:
2.5 against 15 minutes of one core for the flat tablet), so many of them make their mean's error
small and the difference's error is then nearly that of the study beds alone (pairs differ by the
scatter of both; the beds of a pair decorrelate within a second of rotation, so pairing gains
little).

usage: quick_vs_study.py OUT        (prints markdown tables; exit 0 always)
"""
import json
import math
import os
import pathlib
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from replica_stats import combine  # noqa: E402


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


def paired_differences(quick, study):
    """(quantity, difference, its standard error) of one pair of beds."""
    out = []
    for key in ("com_angle_deg", "repose_angle_deg"):
        a, b = quick["bed"].get(key), study["bed"].get(key)
        if a is None or b is None:
            continue
        sa = (quick["bed"][key + "_std"] or 0.0) / math.sqrt(quick["bed"][key + "_neff"] or 1.0)
        sb = (study["bed"][key + "_std"] or 0.0) / math.sqrt(study["bed"][key + "_neff"] or 1.0)
        out.append((key, a - b, math.hypot(sa, sb)))
    by_angle = {p["spray_angle_deg"]: p for p in study["sweep"]["points"]}
    for p in quick["sweep"]["points"]:
        q = by_angle.get(p["spray_angle_deg"])
        if q is None or None in (p["thickness_ratio"], q["thickness_ratio"]):
            continue
        out.append(("thickness ratio at %g deg" % p["spray_angle_deg"],
                    p["thickness_ratio"] - q["thickness_ratio"],
                    math.hypot(p["thickness_ratio_stderr"], q["thickness_ratio_stderr"])))
    return out


def replicated(out):
    """Per shape with seeds: the mean paired difference over the seeds."""
    import re
    shapes = {}
    for quick_dir in sorted(out.glob("*-s*-quick")):
        m = re.match(r"(.+)-s(\d+)-quick$", quick_dir.name)
        study_dir = out / (quick_dir.name[:-len("-quick")] + "-study")
        if not m or not (study_dir / "sweep.json").exists():
            continue
        pair = [{"bed": load(d / "bed.json"), "sweep": load(d / "sweep.json")}
                for d in (quick_dir, study_dir)]
        shapes.setdefault(m.group(1), []).append((int(m.group(2)), paired_differences(*pair)))
    if not shapes:
        return
    print()
    print("| shape | quantity | seeds | each pair's difference (quick - study) | mean difference | combined SE | 2 SE |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for shape, pairs in shapes.items():
        quantities = [q for q, _, _ in pairs[0][1]]
        for quantity in quantities:
            values, errors = [], []
            for _, diffs in pairs:
                for q, d, s in diffs:
                    if q == quantity:
                        values.append(d)
                        errors.append(s)
            mean, se = combine(values, errors)
            each = ", ".join("%+.3f" % v for v in values)
            print("| %s | %s | %d | %s | %+.3f | %.3f | %.3f |" % (
                shape, quantity, len(values), each, mean, se, 2 * se))


def bed_values(run):
    """(quantity, value, its standard error) of one bed: its bed metrics and ratios."""
    out = []
    for key in ("com_angle_deg", "repose_angle_deg"):
        value = run["bed"].get(key)
        if value is None:
            continue
        se = (run["bed"][key + "_std"] or 0.0) / math.sqrt(run["bed"][key + "_neff"] or 1.0)
        out.append((key, value, se))
    for p in run["sweep"]["points"]:
        if p["thickness_ratio"] is not None:
            out.append(("thickness ratio at %g deg" % p["spray_angle_deg"], p["thickness_ratio"],
                        p["thickness_ratio_stderr"]))
    return out


def unpaired(out):
    """Per shape: every quick bed against every study bed (see the module's documentation)."""
    import re
    beds = {}
    for run_dir in sorted(out.glob("*-s*-*")):
        m = re.match(r"(.+)-s(\d+)-(quick|study)$", run_dir.name)
        if not m or not (run_dir / "sweep.json").exists() or not (run_dir / "bed.json").exists():
            continue
        run = {"bed": load(run_dir / "bed.json"), "sweep": load(run_dir / "sweep.json")}
        beds.setdefault(m.group(1), {}).setdefault(m.group(3), []).append(bed_values(run))
    rows = []
    for shape, runs in sorted(beds.items()):
        if not runs.get("quick") or not runs.get("study"):
            continue
        quantities = [q for q, _, _ in runs["quick"][0]]
        for quantity in quantities:
            means = {}
            for preset in ("quick", "study"):
                values = [(v, s) for run in runs[preset] for q, v, s in run if q == quantity]
                means[preset] = (len(values),) + combine([v for v, _ in values],
                                                         [s for _, s in values])
            (nq, mq, sq), (ns, ms, ss) = means["quick"], means["study"]
            se = math.hypot(sq, ss)
            rows.append("| %s | %s | %d | %.3f +- %.3f | %d | %.3f +- %.3f | %+.3f | %.3f | %.3f |" % (
                shape, quantity, nq, mq, sq, ns, ms, ss, mq - ms, se, 2 * se))
    if not rows:
        return
    print()
    print("| shape | quantity | quick beds | quick mean | study beds | study mean "
          "| difference (quick - study) | SE | 2 SE |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for row in rows:
        print(row)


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
            continue
        rows = bed_rows(load(quick_dir / "bed.json"), load(study_dir / "bed.json"))
        rows += ratio_rows(load(quick_dir / "sweep.json"), load(study_dir / "sweep.json"))
        for row in rows:
            print("| %s | %s |" % (shape, " | ".join(row)))
    replicated(out)
    unpaired(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
