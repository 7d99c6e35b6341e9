#!/usr/bin/env python3
"""Self-tests of optimum_at_study_stiffness.py (run: python3 validation/test_optimum_at_study_stiffness.py).

1. Replicas all at (0.90, 1.10) cross 1 at 45 degrees, with no spread; pairs all offset by
   (+0.05, +0.05) put the study's ratios at (0.85, 1.05), which cross at 52.5 degrees.
2. Replicas drawn from normal ratios (sd 0.03 at each angle, independent): the bootstrap's sd of
   the quick crossing matches the delta method's, 30 sqrt((r60 - 1)^2 s30^2 + (1 - r30)^2 s60^2)
   / (r60 - r30)^2 / sqrt(n), within 15 %.
3. The command reads a reproduction.json and pair folders as pancoat and
   quick_vs_study_series.sh write them, and prints both rows.
"""
import io
import json
import math
import os
import pathlib
import random
import sys
import tempfile
from contextlib import redirect_stdout

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import optimum_at_study_stiffness as opt  # noqa: E402


def test_exact_crossings():
    replicas = [(0.90, 1.10)] * 8
    angle, sd, low, high = opt.summary(replicas, None)
    assert abs(angle - 45.0) < 1e-12 and sd < 1e-12 and low == high, (angle, sd, low, high)
    angle, sd, low, high = opt.summary(replicas, [(0.05, 0.05)] * 5)
    assert abs(angle - 52.5) < 1e-12 and sd < 1e-12, (angle, sd)


def test_bootstrap_spread_matches_the_delta_method():
    rng = random.Random(7)
    n, s = 40, 0.03
    replicas = [(rng.gauss(0.88, s), rng.gauss(1.05, s)) for _ in range(n)]
    r30, r60 = opt.mean_pair(replicas)
    s30 = math.sqrt(sum((a - r30) ** 2 for a, _ in replicas) / (n - 1))
    s60 = math.sqrt(sum((b - r60) ** 2 for _, b in replicas) / (n - 1))
    delta = 30.0 * math.hypot((r60 - 1.0) * s30, (1.0 - r30) * s60) / (r60 - r30) ** 2
    _, sd, low, high = opt.summary(replicas, None)
    expected = delta / math.sqrt(n)
    assert abs(sd / expected - 1.0) < 0.15, (sd, expected)
    assert low < opt.crossing(r30, r60) < high


def test_the_command_reads_pancoat_outputs():
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        rows = [{"shape": "flat", "spray_angle_deg": a,
                 "replica_thickness_ratios": [[r, 0.01] for r in ratios]}
                for a, ratios in ((30.0, (0.88, 0.90, 0.92)), (60.0, (1.04, 1.05, 1.06)))]
        (tmp / "reproduction.json").write_text(json.dumps({"rows": rows}))
        for seed, (q30, q60, s30, s60) in enumerate(
                ((0.90, 1.06, 0.88, 1.05), (0.91, 1.04, 0.90, 1.04)), start=1):
            for preset, (a, b) in (("quick", (q30, q60)), ("study", (s30, s60))):
                folder = tmp / "pairs" / ("flat-s%d-%s" % (seed, preset))
                folder.mkdir(parents=True)
                points = [{"spray_angle_deg": 30.0, "thickness_ratio": a, "thickness_ratio_stderr": 0.01},
                          {"spray_angle_deg": 60.0, "thickness_ratio": b, "thickness_ratio_stderr": 0.01}]
                (folder / "sweep.json").write_text(json.dumps({"points": points}))
                (folder / "bed.json").write_text("{}")
        out = io.StringIO()
        with redirect_stdout(out):
            rc = opt.main(["x", str(tmp / "reproduction.json"), str(tmp / "pairs")])
        assert rc == 0
        text = out.getvalue()
        # Quick: mean (0.90, 1.05), crossing 30 + 30 * 0.10 / 0.15 = 50.0; offsets (+0.015,
        # +0.005): study (0.885, 1.045), crossing 30 + 30 * 0.115 / 0.16 = 51.5625.
        assert "| quick preset | 3 | - | 0.900 / 1.050 |" in text, text
        assert "| 50.0 |" in text and "| 51.6 |" in text, text
        assert opt.main(["x", str(tmp / "missing.json"), str(tmp / "pairs")]) == 2


if __name__ == "__main__":
    for name, test in sorted(globals().items()):
        if name.startswith("test_") and callable(test):
            test()
            print("ok", name)
