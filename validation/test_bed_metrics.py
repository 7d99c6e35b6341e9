#!/usr/bin/env python3
"""Self-tests of bed_metrics.py against closed forms (run: python3 validation/test_bed_metrics.py).

1. A bed filling a circular segment below a straight surface tilted by beta: the COM must be the
   analytic segment centroid, at distance (2/3) Rc^3 sin^3(alpha) / (Rc^2 (alpha - sin a cos a))
   from the axis along the surface's downward normal, so com_angle = beta and repose = beta.
2. The same bed written as a pancoat CSV (axis z, gravity -y) and as a LIGGGHTS 7-sphere dump
   (axis x, gravity -z, mapping (x_L, y_L, z_L) = (z_P, x_P, y_P)) gives the same metrics.
3. Reversing the rotation sense (--axis -x) mirrors the horizontal offset and the angles.
4. effective_frames: white noise gives neff ~ n; AR(1) with phi gives neff ~ n (1-phi)/(1+phi).
"""
import gzip
import io
import json
import math
import os
import sys
import tempfile
from contextlib import redirect_stdout

import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bed_metrics  # noqa: E402

R_MM = 35.8
RC_MM = 33.8  # radius reachable by tablet centres in the synthetic bed
LENGTH_MM = 150.0
RING_MM = 2.495


def segment_bed(rng, n, beta_deg, depth_mm):
    """n points uniform in {r < RC, below the line at angle beta whose distance from the axis is
    depth_mm (line above the axis when depth_mm > 0)}, uniform in axial position.
    Returns (h, v, a) in mm, plus the analytic COM (h, v)."""
    beta = math.radians(beta_deg)
    normal_up = np.array([-math.sin(beta), math.cos(beta)])  # unit normal pointing above the surface
    pts = []
    while sum(len(p) for p in pts) < n:
        hv = rng.uniform(-RC_MM, RC_MM, size=(4 * n, 2))
        inside = (np.hypot(hv[:, 0], hv[:, 1]) < RC_MM) & (hv @ normal_up < depth_mm)
        pts.append(hv[inside])
    hv = np.concatenate(pts)[:n]
    a = rng.uniform(-LENGTH_MM / 2 + 4, LENGTH_MM / 2 - 4, size=n)
    # analytic centroid of the segment on the far side of the chord at signed distance depth
    alpha = math.acos(-depth_mm / RC_MM)  # half-angle of the segment (> pi/2 when depth > 0)
    area = RC_MM**2 * (alpha - math.sin(alpha) * math.cos(alpha))
    dist = (2.0 / 3.0) * RC_MM**3 * math.sin(alpha) ** 3 / area
    com = -dist * normal_up
    return hv[:, 0], hv[:, 1], a, com


def write_csv(path, frames_hva):
    with open(path, "w") as f:
        f.write("time,tablet,x,y,z,qw,qx,qy,qz\n")
        for k, (h, v, a) in enumerate(frames_hva):
            for i in range(len(h)):  # pancoat: x = h, y = up, z = axis (all in m)
                f.write("%.3f,%d,%.7e,%.7e,%.7e,1,0,0,0\n" % (k * 0.05, i, h[i] / 1e3, v[i] / 1e3, a[i] / 1e3))


def write_dump(path, frames_hva, dt_s, steps_per_frame):
    ang = np.arange(6) * math.pi / 3
    ring = np.stack([np.zeros(7), np.r_[0, RING_MM * np.cos(ang)], np.r_[0, RING_MM * np.sin(ang)]], 1)
    with gzip.open(path, "wt") as f:
        for k, (h, v, a) in enumerate(frames_hva):
            n = len(h)
            f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (k * steps_per_frame, 7 * n))
            f.write("ITEM: BOX BOUNDS ff ff ff\n-0.08 0.08\n-0.04 0.04\n-0.04 0.04\n")
            f.write("ITEM: ATOMS id type mol x y z radius\n")
            atom = 1
            for i in range(n):
                centre = np.array([a[i], h[i], v[i]])  # LIGGGHTS: x = axis, y = h, z = up
                for s in ring:  # a disc in the x-z plane (any orientation: centre = mean)
                    p = (centre + np.array([s[1], s[0], s[2]])) / 1e3
                    f.write("%d 1 %d %.7e %.7e %.7e 0.00152\n" % (atom, i + 1, p[0], p[1], p[2]))
                    atom += 1


def run_metrics(args):
    buf = io.StringIO()
    with redirect_stdout(buf):
        rc = bed_metrics.main(args)
    assert rc == 0, "bed_metrics failed on %s" % args
    return json.loads(buf.getvalue())


def check(cond, msg):
    if not cond:
        raise AssertionError(msg)
    print("ok  ", msg)


def test_segment_closed_form(tmp):
    rng = np.random.default_rng(7)
    for beta, depth, n in ((30.0, 8.0, 60000), (40.0, -3.0, 60000)):
        frames, coms = [], []
        for _ in range(3):
            h, v, a, com = segment_bed(rng, n, beta, depth)
            frames.append((h, v, a))
        path = os.path.join(tmp, "seg_%g.csv" % beta)
        write_csv(path, frames)
        out = run_metrics([path, "--start", "0"])
        check(abs(out["com_horizontal_mm"] - com[0]) < 0.15,
              "beta %g: COM h %.3f vs analytic %.3f mm" % (beta, out["com_horizontal_mm"], com[0]))
        check(abs(out["com_vertical_mm"] - com[1]) < 0.15,
              "beta %g: COM v %.3f vs analytic %.3f mm" % (beta, out["com_vertical_mm"], com[1]))
        check(abs(out["com_angle_deg"] - beta) < 0.5,
              "beta %g: COM angle %.2f deg vs %.1f" % (beta, out["com_angle_deg"], beta))
        check(abs(out["repose_angle_deg"] - beta) < 1.0,
              "beta %g: repose angle %.2f deg vs %.1f" % (beta, out["repose_angle_deg"], beta))


def test_frames_agree_and_mirror(tmp):
    rng = np.random.default_rng(11)
    frames = [segment_bed(rng, 1000, 32.0, 6.0)[:3] for _ in range(4)]
    csv_path = os.path.join(tmp, "bed.csv")
    dump_path = os.path.join(tmp, "bed.dump.gz")
    write_csv(csv_path, frames)
    write_dump(dump_path, frames, 1e-5, 5000)
    a = run_metrics([csv_path, "--start", "0"])
    b = run_metrics([dump_path, "--start", "0"])
    check(a["frames"] == b["frames"] == 4, "4 frames read from CSV and dump")
    for m in bed_metrics.METRICS:
        check(abs(a[m] - b[m]) < 1e-3, "%s: CSV %.4f == dump %.4f" % (m, a[m], b[m]))
    c = run_metrics([dump_path, "--start", "0", "--axis=-x"])
    check(abs(c["com_horizontal_mm"] + b["com_horizontal_mm"]) < 1e-6, "reversed rotation mirrors COM h")
    check(abs(c["com_angle_deg"] + b["com_angle_deg"]) < 1e-6, "reversed rotation mirrors COM angle")
    # the surface bins are not mirror-symmetric, so the fitted slope changes slightly
    check(abs(c["repose_angle_deg"] + b["repose_angle_deg"]) < 3.0, "reversed rotation mirrors repose angle")
    late = run_metrics([dump_path, "--start", "0.1"])
    check(late["frames"] == 2, "--start 0.1 keeps the frames at 0.10 and 0.15 s (step*dt)")


def test_effective_frames():
    rng = np.random.default_rng(3)
    n = 4000
    white = rng.normal(size=n)
    ne = bed_metrics.effective_frames(white)
    check(0.8 * n < ne <= n, "white noise neff %.0f of %d" % (ne, n))
    phi = 0.8
    x = np.zeros(n)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + rng.normal()
    ne = bed_metrics.effective_frames(x)
    expect = n * (1 - phi) / (1 + phi)
    check(0.7 * expect < ne < 1.4 * expect, "AR(1) phi=0.8 neff %.0f vs %.0f" % (ne, expect))


def main():
    with tempfile.TemporaryDirectory() as tmp:
        test_segment_closed_form(tmp)
        test_frames_agree_and_mirror(tmp)
    test_effective_frames()
    print("all bed_metrics tests passed")


if __name__ == "__main__":
    main()
