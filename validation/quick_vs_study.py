#!/usr/bin/env python3
"""Tabulate validation/quick_vs_study.sh: the quick preset against the study's stiffness on the
same settled bed, per shape. Bed metrics (bed_metrics.py, from t = 1 s) agree when their means
differ by at most two combined standard errors (std / sqrt(neff)); thickness ratios (pancoat
sweep, batch-means standard errors) likewise.

With several seeds (quick_vs_study.sh ... SEED: folders SHAPE-sSEED-{quick,study}), each pair of
beds is a replica: per shape and quantity, the mean paired difference (quick - study) over the
seeds, with the standard error of the pairs' scatter and a Student-t interval (see `replicated`),
for the ratios over all frames and over the frames from t = 1 s (sweep_late.json or
late/sweep.json, when there).

Every quick bed of a shape is also set against every study bed of it, unpaired: the mean over
the quick beds minus the mean over the study beds, each mean with its standard error combining
the beds' scatter with their own errors (DerSimonian-Laird, as crates/coating/src/replicas.rs;
written here again in Python, validation/replica_stats.py), the two added in quadrature. That is
the error of two independent samples (larger than the paired one where the beds of a pair move
together), and the table to read when quick beds without a study bed are added
(quick_vs_study.sh with QUICK_ONLY=1).

usage: quick_vs_study.py OUT        (prints markdown tables; exit 0 always)
"""
import json
import math
import os
import pathlib
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from replica_stats import combine  # noqa: E402


def load(path):
    with open(path) as f:
        return json.load(f)


def metric_error(bed, key):
    """The standard error of a bed metric of bed_metrics.py: its std / sqrt(neff)."""
    return (bed[key + "_std"] or 0.0) / math.sqrt(bed[key + "_neff"] or 1.0)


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
        sa, sb = metric_error(quick, key), metric_error(study, key)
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


# Two-sided 95 % quantiles of Student's t for 1-30 degrees of freedom (standard tables).
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
       2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
       2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def t95(dof):
    """Two-sided 95 % quantile of Student's t (1.96 beyond the table)."""
    return T95[dof - 1] if dof <= len(T95) else 1.96


def paired_values(quick, study):
    """(quantity, quick value, study value, the pair's batch-means error of the difference) of
    each quantity both beds have (see `bed_values`)."""
    in_study = {q: (v, e) for q, v, e in bed_values(study)}
    return [(q, v, in_study[q][0], math.hypot(e, in_study[q][1]))
            for q, v, e in bed_values(quick) if q in in_study]


def load_run(run_dir):
    """A bed's bed.json, sweep.json and, when there, sweep_late.json (or late/sweep.json)."""
    run = {"bed": load(run_dir / "bed.json"), "sweep": load(run_dir / "sweep.json")}
    for late in (run_dir / "sweep_late.json", run_dir / "late" / "sweep.json"):
        if late.exists():
            run["sweep_late"] = load(late)
            break
    return run


def correlation(xs, ys):
    """Pearson's correlation of two lists (nan when either does not vary)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def replicated(out):
    """Per shape with seeds: the mean paired difference over the seeds, of the quick bed and of
    each bed at a stiffness between (SHAPE-sSEED-eSCALE, validation/stiffness_between.sh) against
    the study bed of the same seed.

    The pairs are independent (each seed fills its own bed), so the mean difference's standard
    error is the pairs' scatter, sd / sqrt(n), with a Student-t interval. The two beds of a pair
    need not be independent of each other: they start from one settled bed and agree tablet by
    tablet for about half a second, so their ratios may move together from seed to seed (the
    correlation column); the scatter of the differences holds whatever that correlation is.
    The column before it is what the pairs' own batch-means errors would give if the two beds
    of a pair were independent (DerSimonian-Laird over the pairs); the two agree when the beds
    of a pair are nearly independent.
    """
    shapes = {}
    for run_dir in sorted(out.glob("*-s*-*")):
        m = re.match(r"(.+)-s(\d+)-(quick|e[0-9.e+-]+)$", run_dir.name)
        if not m or not (run_dir / "sweep.json").exists():
            continue
        study_dir = out / ("%s-s%s-study" % (m.group(1), m.group(2)))
        if not (study_dir / "sweep.json").exists():
            continue
        values = paired_values(load_run(run_dir), load_run(study_dir))
        shapes.setdefault((m.group(1), m.group(3)), []).append((int(m.group(2)), values))
    if not shapes:
        return
    print()
    print("| shape | beds | quantity | pairs | each pair's difference, by seed "
          "| mean difference | SE (pairs' scatter) | 95 % interval (t) "
          "| SE if the beds of a pair were independent | correlation of the pair's beds |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (shape, label), pairs in sorted(shapes.items(), key=lambda item: (item[0][0], item[0][1] != "quick", item[0][1])):
        pairs.sort()
        beds = "%s - study" % label
        quantities = []
        for _, values in pairs:
            quantities += [q for q, _, _, _ in values if q not in quantities]
        for quantity in quantities:
            rows = [(a, b, s) for _, values in pairs for q, a, b, s in values if q == quantity]
            n = len(rows)
            diffs = [a - b for a, b, _ in rows]
            mean = sum(diffs) / n
            each = ", ".join("%+.3f" % d for d in diffs)
            _, independent = combine(diffs, [s for _, _, s in rows])
            if n < 2:
                print("| %s | %s | %s | 1 | %s | %+.3f | - | - | %.3f | - |" % (
                    shape, beds, quantity, each, mean, independent))
                continue
            sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1))
            se = sd / math.sqrt(n)
            half = t95(n - 1) * se
            rho = correlation([a for a, _, _ in rows], [b for _, b, _ in rows])
            print("| %s | %s | %s | %d | %s | %+.3f | %.3f | %+.3f to %+.3f | %.3f | %.2f |" % (
                shape, beds, quantity, n, each, mean, se, mean - half, mean + half, independent,
                rho))


def bed_values(run):
    """(quantity, value, its standard error) of one bed: its bed metrics and ratios."""
    out = []
    for key in ("com_angle_deg", "repose_angle_deg"):
        value = run["bed"].get(key)
        if value is None:
            continue
        out.append((key, value, metric_error(run["bed"], key)))
    for sweep, window in (("sweep", "all frames"), ("sweep_late", "frames from 1 s")):
        for p in run.get(sweep, {}).get("points", []):
            if p["thickness_ratio"] is not None:
                out.append(("thickness ratio at %g deg, %s" % (p["spray_angle_deg"], window),
                            p["thickness_ratio"], p["thickness_ratio_stderr"]))
    return out


def unpaired(out):
    """Per shape: every quick bed against every study bed (see the module's documentation)."""
    beds = {}
    for run_dir in sorted(out.glob("*-s*-*")):
        m = re.match(r"(.+)-s(\d+)-(quick|study)$", run_dir.name)
        if not m or not (run_dir / "sweep.json").exists() or not (run_dir / "bed.json").exists():
            continue
        run = load_run(run_dir)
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
