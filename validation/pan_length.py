#!/usr/bin/env python3
"""Tabulates validation/pan_length.sh: per shape, pan length and spray angle, the thickness ratio,
the relative difference of the cylinder's and the cone's normalised sample ratios from it, and the
fraction of the spray zone behind the nozzle plane, each the mean over the seeds with the standard
error of that mean (the seeds' scatter: the sweep gives no error for a sample ratio).

usage: pan_length.py OUT
"""
import glob
import json
import math
import os
import re
import sys


def mean_se(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, math.sqrt(var / n)


def cell(values, scale=1.0, digits=3, unit=""):
    m, s = mean_se([v * scale for v in values])
    return f"{m:+.{digits}f}{unit}" if math.isnan(s) else f"{m:+.{digits}f} +- {s:.{digits}f}{unit}"


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    cases = {}
    for path in sorted(glob.glob(os.path.join(sys.argv[1], "*-L*-s*"))):
        m = re.match(r"(.+)-L(\d+)-s(\d+)$", os.path.basename(path))
        sweep = os.path.join(path, "sweep.json")
        if not m or not os.path.exists(sweep):
            continue
        for p in json.load(open(sweep))["points"]:
            key = (m.group(1), int(m.group(2)), p["spray_angle_deg"])
            cases.setdefault(key, []).append(p)
    print("| shape | pan length (mm) | angle (deg) | seeds | thickness ratio | cylinder - thickness"
          " | cone - thickness | zone behind the nozzle plane |")
    print("|" + " --- |" * 8)
    for (shape, length, angle), points in sorted(cases.items()):
        ratio = [p["thickness_ratio"] for p in points]
        cyl = [p["normalised_sample_ratio_cylinder"] / p["thickness_ratio"] - 1 for p in points]
        cone = [p["normalised_sample_ratio_cone"] / p["thickness_ratio"] - 1 for p in points]
        behind = [p.get("fraction_of_zone_behind_nozzle_plane") or 0.0 for p in points]
        m, _ = mean_se(ratio)
        print(f"| {shape} | {length} | {angle:.0f} | {len(points)} | {m:.3f} | {cell(cyl, 100, 1, ' %')}"
              f" | {cell(cone, 100, 1, ' %')} | {cell(behind, 100, 2, ' %')} |")


if __name__ == "__main__":
    main()
