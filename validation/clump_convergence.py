#!/usr/bin/env python3
"""Tabulates validation/clump_convergence.sh: per shape and sphere count, the bed (centre-of-mass
angle, dynamic angle of repose), the thickness ratios at 30 and 60 degrees and the angle where the
ratio crosses 1, each the mean over the seeds with its standard error, and the cost (wall seconds
per run and sphere-steps per second over the whole simulation: fill, settle and rotation).

usage: clump_convergence.py OUT [--markdown]

Standard errors over seeds combine the seeds' scatter with each run's own error (batch means for
the ratios, the effective number of frames for the bed metrics) as pancoat's replicas do: the
DerSimonian-Laird between-seed variance tau^2, then sqrt(sum(s_i^2 + tau^2)) / n for the plain mean
(crates/coating/src/replicas.rs; written here again, independently, in Python).

The best angle is where the seeds' mean ratio curve crosses 1 (linear between the two bracketing
angles), its uncertainty from the combined errors of those two ratios.

Convergence: a count agrees with a larger one when every quantity differs by less than twice their
combined standard error; a count is converged when it agrees with every larger count measured. The
default count of a shape is its smallest converged count.
"""
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from replica_stats import combine  # noqa: E402

QUANTITIES = [
    ("com_angle_deg", "COM angle (deg)"),
    ("repose_angle_deg", "repose (deg)"),
    ("ratio30", "ratio 30 deg"),
    ("ratio60", "ratio 60 deg"),
    ("best_angle_deg", "best angle (deg)"),
]


def crossing(points):
    """Angle where the mean ratio crosses 1, with its uncertainty; None when it does not."""
    for a, b in zip(points, points[1:]):
        (xa, ra, sa), (xb, rb, sb) = a, b
        if (ra - 1.0) * (rb - 1.0) <= 0 and ra != rb:
            f = (1.0 - ra) / (rb - ra)
            x = xa + f * (xb - xa)
            slope = (rb - ra) / (xb - xa)
            u = math.sqrt(((1 - f) * sa) ** 2 + (f * sb) ** 2) / abs(slope)
            return x, u
    return None


def load(out):
    cases = {}
    for path in sorted(glob.glob(os.path.join(out, "*-n*-s*"))):
        m = re.match(r"(.+)-n(\d+)-s(\d+)$", os.path.basename(path))
        if not m or not os.path.exists(os.path.join(path, "sweep.json")):
            continue
        shape, count, seed = m.group(1), int(m.group(2)), int(m.group(3))
        bed = json.load(open(os.path.join(path, "bed.json")))
        sweep = json.load(open(os.path.join(path, "sweep.json")))
        points = {round(p["spray_angle_deg"], 6): p for p in sweep["points"]}
        wall = float(open(os.path.join(path, "wall_s")).read())
        cases.setdefault((shape, count), []).append({
            "seed": seed, "bed": bed, "points": points, "wall_s": wall,
            "sphere_steps_per_s": sphere_steps(path, count) / wall,
        })
    return cases


def sphere_steps(path, count):
    """Sphere-steps of the whole simulation (fill, settle, rotation): the last diagnostics row's
    step count times the spheres of the bed."""
    with open(os.path.join(path, "diagnostics.csv")) as f:
        rows = [line.strip().split(",") for line in f if line.strip()]
    header, last = rows[0], rows[-1]
    return float(last[header.index("steps")]) * float(last[header.index("tablets")]) * count


def bed_value(bed, key):
    """A bed metric and its standard error from its effective number of frames."""
    mean, std, neff = bed[key], bed.get(key + "_std"), bed.get(key + "_neff")
    if isinstance(mean, dict):
        mean, std, neff = mean.get("mean"), mean.get("std"), mean.get("neff", neff)
    se = std / math.sqrt(max(neff or 1.0, 1.0)) if std is not None else 0.0
    return mean, se


def summarise(runs):
    row = {"seeds": len(runs), "wall_s": sum(r["wall_s"] for r in runs) / len(runs),
           "sphere_steps_per_s": sorted(r["sphere_steps_per_s"] for r in runs)[len(runs) // 2]}
    for key in ("com_angle_deg", "repose_angle_deg"):
        vals = [bed_value(r["bed"], key) for r in runs]
        row[key] = combine([v for v, _ in vals], [s for _, s in vals])
    for angle, key in ((30.0, "ratio30"), (60.0, "ratio60")):
        row[key] = combine([r["points"][angle]["thickness_ratio"] for r in runs],
                           [r["points"][angle]["thickness_ratio_stderr"] for r in runs])
    angles = sorted(runs[0]["points"])
    curve = []
    for a in angles:
        m, s = combine([r["points"][a]["thickness_ratio"] for r in runs],
                       [r["points"][a]["thickness_ratio_stderr"] for r in runs])
        curve.append((a, m, s))
    cross = crossing(curve)
    row["best_angle_deg"] = cross if cross else (float("nan"), float("nan"))
    behind = [r["points"][60.0].get("fraction_of_zone_behind_nozzle_plane") or 0.0 for r in runs]
    row["behind_nozzle_60"] = sum(behind) / len(behind)
    return row


def agrees(a, b):
    for key, _ in QUANTITIES:
        (ma, sa), (mb, sb) = a[key], b[key]
        if not (math.isfinite(ma) and math.isfinite(mb)):
            if math.isfinite(ma) != math.isfinite(mb):
                return False
            continue
        if abs(ma - mb) > 2.0 * math.hypot(sa, sb):
            return False
    return True


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    out = sys.argv[1]
    cases = load(out)
    shapes = sorted({s for s, _ in cases}, key=lambda s: ["biconvex", "flat", "ellipse", "star"].index(s)
                    if s in ["biconvex", "flat", "ellipse", "star"] else 9)
    defaults = {}
    print("| shape | spheres | seeds | " + " | ".join(label for _, label in QUANTITIES)
          + " | zone behind nozzle plane, 60 deg | wall s per run | sphere-steps/s (median)"
          + " | agrees with every larger count |")
    print("|" + " --- |" * (len(QUANTITIES) + 7))
    for shape in shapes:
        counts = sorted(c for s, c in cases if s == shape)
        rows = {c: summarise(cases[(shape, c)]) for c in counts}
        converged = {c: all(agrees(rows[c], rows[d]) for d in counts if d > c) for c in counts}
        smallest = next((c for c in counts if converged[c] and c != counts[-1]), None)
        defaults[shape] = smallest
        for c in counts:
            r = rows[c]
            cells = []
            for key, _ in QUANTITIES:
                m, s = r[key]
                digits = 1 if key.endswith("deg") else 3
                cells.append("-" if not math.isfinite(m) else f"{m:.{digits}f} +- {s:.{digits}f}")
            verdict = "(largest)" if c == counts[-1] else ("yes" if converged[c] else "no")
            print(f"| {shape} | {c} | {r['seeds']} | " + " | ".join(cells)
                  + f" | {100 * r['behind_nozzle_60']:.2f} % | {r['wall_s']:.0f}"
                  + f" | {r['sphere_steps_per_s']:.2e} | {verdict} |")
    print()
    for shape, count in defaults.items():
        print(f"{shape}: smallest converged count {count if count else 'none below the largest'}")


if __name__ == "__main__":
    main()
