#!/usr/bin/env python3
"""The sample-ratio claims of a reproduction with more rays: for each shape and angle, the
relative difference of the normalised sample ratio (cylinder and cone rays) from the thickness
ratio in each replica's re-sweep, their mean and standard error (the replicas' scatter, which
holds each sweep's own ray sampling noise: sd / sqrt(n)), and the verdict on "within 5 %" (two
standard errors, as pancoat reproduce judges).

usage: replica_rays.py SWEEPS
  SWEEPS holds one folder per replica, SHAPE-replica-K, each with the sweep.json of
  `pancoat sweep DIR/SHAPE/replica-K/trajectory.pctraj --spray-angle 30 --spray-angle 60
  --rays 60 --out SWEEPS/SHAPE-replica-K` (DIR: a `pancoat reproduce --replicas N` output).
"""
import glob
import json
import math
import os
import statistics
import sys


def main():
    sweeps = sys.argv[1]
    print("| shape | angle (deg) | ray type | replicas | sample - thickness ratio | within 5 % |")
    print("| --- | --- | --- | --- | --- | --- |")
    for shape in ("biconvex", "flat", "ellipse", "star"):
        runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(sweeps, f"{shape}-replica-*", "sweep.json")))]
        if len(runs) < 2:
            continue
        for angle in (30, 60):
            points = [next(p for p in r["points"] if round(p["spray_angle_deg"]) == angle) for r in runs]
            for kind in ("cylinder", "cone"):
                d = [100 * (p[f"normalised_sample_ratio_{kind}"] / p["thickness_ratio"] - 1) for p in points]
                mean, se = statistics.mean(d), statistics.stdev(d) / math.sqrt(len(d))
                low, high = mean - 2 * se, mean + 2 * se
                verdict = "yes" if -5 <= low and high <= 5 else ("**no**" if high < -5 or low > 5 else "undecided")
                print(f"| {shape} | {angle} | {kind} | {len(d)} | {mean:+.1f} +- {se:.1f} % | {verdict} |")


if __name__ == "__main__":
    main()
