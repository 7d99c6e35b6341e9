#!/usr/bin/env python3
"""Tabulates validation/soup/soup_pan.sh: per pan (closed, soup) the bed's centre-of-mass angle
and dynamic angle of repose (from t = 1 s) and the thickness ratios at 30 and 60 degrees, each the
mean over the seeds with a standard error combining their scatter with each run's own error
(DerSimonian-Laird, validation/replica_stats.py), and whether soup and closed agree within two
combined standard errors.

usage: soup_pan.py OUT
"""
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from replica_stats import combine  # noqa: E402


def runs(out, pan):
    found = []
    for d in sorted(glob.glob(os.path.join(out, f"{pan}-s*"))):
        if re.search(r"-s\d+$", d) and os.path.exists(os.path.join(d, "sweep.json")):
            bed = json.load(open(os.path.join(d, "bed.json")))
            sweep = json.load(open(os.path.join(d, "sweep.json")))
            found.append((bed, {round(p["spray_angle_deg"]): p for p in sweep["points"]}))
    return found


def bed_value(bed, key):
    std, neff = bed[key + "_std"], bed[key + "_neff"]
    return bed[key], std / math.sqrt(max(neff, 1.0))


def quantities(found):
    rows = {}
    for key, label in (("com_angle_deg", "bed COM angle (deg)"), ("repose_angle_deg", "dynamic angle of repose (deg)")):
        rows[label] = combine(*zip(*[bed_value(bed, key) for bed, _ in found]))
    for angle in (30, 60):
        values = [(p[angle]["thickness_ratio"], p[angle]["thickness_ratio_stderr"]) for _, p in found]
        rows[f"thickness ratio at {angle} deg"] = combine(*zip(*values))
    return rows


def main():
    out = sys.argv[1]
    closed, soup = runs(out, "closed"), runs(out, "soup")
    if not closed or not soup:
        sys.exit(f"soup_pan.py: no finished runs of both pans in {out}")
    a, b = quantities(closed), quantities(soup)
    print(f"| quantity | closed ({len(closed)} seeds) | soup ({len(soup)} seeds) | difference | 2 SE | agree |")
    print("| --- | --- | --- | --- | --- | --- |")
    for label in a:
        (m1, s1), (m2, s2) = a[label], b[label]
        two_se = 2 * math.hypot(s1, s2)
        agree = "yes" if abs(m2 - m1) <= two_se else "no"
        digits = 3 if "ratio" in label else 2
        print(f"| {label} | {m1:.{digits}f} +- {s1:.{digits}f} | {m2:.{digits}f} +- {s2:.{digits}f} | "
              f"{m2 - m1:+.{digits}f} | {two_se:.{digits}f} | {agree} |")


if __name__ == "__main__":
    main()
