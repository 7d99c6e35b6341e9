#!/usr/bin/env python3
"""Thickness ratios of two pancoat run folders (results.json or coating.json) at each spray
set-up, with their batch-means standard errors; they agree when |a - b| <= 2 sqrt(se_a^2 + se_b^2).
usage: compare_ratios.py RUN_A RUN_B   (exit status 1 when a set-up disagrees)"""
import json, math, os, sys

def setups(folder):
    data = json.load(open(os.path.join(folder, "coating.json")))
    return [(s["spray_angle_deg"], s["thickness_ratio"], s["uncertainty"]["thickness_ratio_stderr"]) for s in data["setups"]]

a, b = sys.argv[1], sys.argv[2]
engine = lambda f: json.load(open(os.path.join(f, "results.json")))["provenance"]["dem_engine"]
print(f"A: {a} ({engine(a)})\nB: {b} ({engine(b)})")
ok = True
for (angle, ra, sa), (angle_b, rb, sb) in zip(setups(a), setups(b)):
    assert angle == angle_b, (angle, angle_b)
    bound = 2 * math.sqrt(sa * sa + sb * sb)
    agree = abs(ra - rb) <= bound
    ok &= agree
    print(f"{angle:5.1f} deg: {ra:.3f} +- {sa:.3f} vs {rb:.3f} +- {sb:.3f}: diff {ra - rb:+.3f}, 2 SE {bound:.3f}, {'agree' if agree else 'DISAGREE'}")
sys.exit(0 if ok else 1)
