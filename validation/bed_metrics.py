#!/usr/bin/env python3
"""Bed metrics of a rotating-drum tablet bed: time-averaged bed centre of mass and dynamic
angle of repose, from a LIGGGHTS per-sphere dump or a pancoat trajectory CSV.

Inputs
  (a) LIGGGHTS dump (plain or .gz), `ITEM: ATOMS id type mol x y z ...`; the spheres of each
      `mol` are averaged to give the tablet centre (the clump is symmetric, so this is the
      geometric centre).  Frame time = TIMESTEP * --dt.
  (b) CSV with header `time,tablet,x,y,z,qw,qx,qy,qz` (pancoat's world frame: axis z,
      gravity -y).  Extra columns are ignored; lines starting with '#' are comments.

Frames (the cross-section plane)
  up  = -gravity direction;  w = rotation vector direction (right-hand rule, the sign of
  --axis says which way the drum turns);  horizontal h = up x w.  With this choice the drum
  wall moves upwards on the +h side (at r = R h: w x r = R up), so a rolling bed leans to +h
  and its free surface rises towards +h; all angles below are then positive.
    pancoat   : --axis +z --gravity -y  -> h = +x (wall rises on +x, as in DESIGN.md)
    LIGGGHTS  : `fix move/mesh ... rotate origin 0 0 0 axis 1 0 0 period 3` turns the drum
                right-handedly about +x (LAMMPS/LIGGGHTS `rotate` convention), so
                --axis +x --gravity -z -> h = +y (wall rises on +y).
  Mapping LIGGGHTS (x, y, z) -> pancoat (z, x, y) is a proper rotation, so the two reports
  are directly comparable.

Metrics per frame, then mean / sample std over the frames with time >= --start
  com_horizontal_mm, com_vertical_mm : bed centre of mass (mean tablet centre, all tablets
                                       of equal mass) relative to the drum axis.
  com_angle_deg   : angle of the COM from the downward vertical, positive towards +h
                    (atan2(h, -v)).
  repose_angle_deg: free-surface angle.  Tablets are binned in horizontal bins (--bin-mm)
                    within axial slices (--slice-mm, ends trimmed by --end-trim-mm); in each
                    (slice, bin) the highest tablet centre is a surface point; points closer
                    than --wall-margin-mm to the drum wall (distance from the axis) are
                    dropped; v = a + b h is fitted by least squares to all surface points;
                    angle = atan(b).
  Each metric also gets `_neff`: the effective number of independent frames,
  n / (1 + 2 sum_k rho_k) with the autocorrelation sum truncated at the first rho_k <= 0
  (initial-positive-sequence estimate), clipped to [1, n].  compare_liggghts.sh uses it.

Output: one JSON object on stdout.
"""
import argparse
import csv
import gzip
import json
import math
import sys

import numpy as np

AXES = {"x": 0, "y": 1, "z": 2}


def parse_direction(text):
    """'+x', '-z', 'y' -> unit vector (numpy array of 3)."""
    t = text.strip().lower()
    sign = -1.0 if t.startswith("-") else 1.0
    name = t.lstrip("+-")
    if name not in AXES:
        raise ValueError("direction %r: expected one of +x -x +y -y +z -z" % text)
    v = np.zeros(3)
    v[AXES[name]] = sign
    return v


class Frame:
    """Orthonormal cross-section frame: h (horizontal, wall rises on +h), up, w (axis)."""

    def __init__(self, axis_text, gravity_text):
        self.w = parse_direction(axis_text)
        self.up = -parse_direction(gravity_text)
        if abs(np.dot(self.w, self.up)) > 1e-12:
            raise ValueError("axis %s and gravity %s must be perpendicular" % (axis_text, gravity_text))
        self.h = np.cross(self.up, self.w)

    def project(self, centres_m):
        """(n,3) world centres in m -> h, v, a coordinates in mm."""
        c_mm = centres_m * 1000.0
        return c_mm @ self.h, c_mm @ self.up, c_mm @ self.w


def open_text(path):
    if path.endswith(".gz"):
        return gzip.open(path, "rt")
    return open(path, "rt")


def read_liggghts_frames(path, dt_s, start_s):
    """Yield (time_s, (n,3) tablet centres in m) for frames with time >= start_s."""
    with open_text(path) as f:
        lineno = 0
        step = None
        natoms = None

        def nextline():
            nonlocal lineno
            line = f.readline()
            lineno += 1
            if not line:
                raise ValueError("%s:%d: unexpected end of file inside a frame" % (path, lineno))
            return line

        while True:
            line = f.readline()
            lineno += 1
            if not line:
                return
            if line.startswith("ITEM: TIMESTEP"):
                step = int(nextline().split()[0])
            elif line.startswith("ITEM: NUMBER OF ATOMS"):
                natoms = int(nextline().split()[0])
            elif line.startswith("ITEM: BOX BOUNDS"):
                for _ in range(3):
                    nextline()
            elif line.startswith("ITEM: ATOMS"):
                if step is None or natoms is None:
                    raise ValueError("%s:%d: ITEM: ATOMS before TIMESTEP/NUMBER OF ATOMS" % (path, lineno))
                cols = line.split()[2:]
                for need in ("mol", "x", "y", "z"):
                    if need not in cols:
                        raise ValueError("%s:%d: dump has no column %r (columns: %s); "
                                         "dump with `id type mol x y z`" % (path, lineno, need, " ".join(cols)))
                time_s = round(step * dt_s, 9)
                rows = [nextline() for _ in range(natoms)]
                if time_s < start_s - 1e-9:
                    continue
                data = np.array([r.split() for r in rows], dtype=float)
                mol = data[:, cols.index("mol")].astype(np.int64)
                xyz = data[:, [cols.index("x"), cols.index("y"), cols.index("z")]]
                yield time_s, mol_centres(mol, xyz)


def mol_centres(mol, xyz):
    """Average the sphere positions of each molecule id -> (n_mol,3)."""
    ids, inverse = np.unique(mol, return_inverse=True)
    sums = np.zeros((len(ids), 3))
    np.add.at(sums, inverse, xyz)
    counts = np.bincount(inverse, minlength=len(ids)).astype(float)
    return sums / counts[:, None]


def read_csv_frames(path, start_s):
    """Yield (time_s, (n,3) centres in m) from `time,tablet,x,y,z,...` CSV, grouped by time."""
    with open_text(path) as f:
        rows = (line for line in f if line.strip() and not line.lstrip().startswith("#"))
        reader = csv.reader(rows)
        header = [h.strip() for h in next(reader)]
        for need in ("time", "tablet", "x", "y", "z"):
            if need not in header:
                raise ValueError("%s: CSV header has no column %r (header: %s); expected "
                                 "time,tablet,x,y,z,qw,qx,qy,qz" % (path, need, ",".join(header)))
        it, ix, iy, iz = (header.index(k) for k in ("time", "x", "y", "z"))
        cur_t = None
        cur = []
        for n, rec in enumerate(reader, start=2):
            try:
                t = float(rec[it])
                p = (float(rec[ix]), float(rec[iy]), float(rec[iz]))
            except (ValueError, IndexError):
                raise ValueError("%s: data row %d is not numeric: %r" % (path, n, rec))
            if cur_t is not None and t != cur_t:
                if cur_t >= start_s - 1e-9:
                    yield cur_t, np.array(cur)
                cur = []
            cur_t = t
            cur.append(p)
        if cur_t is not None and cur_t >= start_s - 1e-9:
            yield cur_t, np.array(cur)


def surface_fit(h, v, a, opts):
    """Least-squares slope of the free surface (see module doc). Returns (angle_deg, npoints)."""
    half = opts.length_mm / 2.0 - opts.end_trim_mm
    keep = np.abs(a) <= half
    h, v, a = h[keep], v[keep], a[keep]
    ib = np.floor(h / opts.bin_mm).astype(np.int64)
    islice = np.floor((a + half) / opts.slice_mm).astype(np.int64)
    key = islice * 100000 + ib
    order = np.lexsort((-v, key))  # per key, highest v first
    key_sorted = key[order]
    first = np.ones(len(order), dtype=bool)
    first[1:] = key_sorted[1:] != key_sorted[:-1]
    top = order[first]
    ht, vt = h[top], v[top]
    inner = np.hypot(ht, vt) <= opts.radius_mm - opts.wall_margin_mm
    ht, vt = ht[inner], vt[inner]
    if len(ht) < 3 or np.ptp(ht) <= 0.0:
        return float("nan"), len(ht)
    slope = np.polyfit(ht, vt, 1)[0]
    return math.degrees(math.atan(slope)), len(ht)


def frame_metrics(centres_m, frame, opts):
    h, v, a = frame.project(centres_m)
    com_h, com_v = float(h.mean()), float(v.mean())
    com_angle = math.degrees(math.atan2(com_h, -com_v))
    repose, npts = surface_fit(h, v, a, opts)
    return {"com_horizontal_mm": com_h, "com_vertical_mm": com_v,
            "com_angle_deg": com_angle, "repose_angle_deg": repose,
            "surface_points": npts, "tablets": len(h)}


def effective_frames(x):
    """n / (1 + 2 sum rho_k), sum truncated at the first rho_k <= 0; clipped to [1, n]."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    if n < 3:
        return float(n)
    d = x - x.mean()
    var = float(np.dot(d, d)) / n
    if var <= 0.0:
        return float(n)
    tau = 1.0
    for k in range(1, n // 2):
        rho = float(np.dot(d[:-k], d[k:])) / (n * var)
        if rho <= 0.0:
            break
        tau += 2.0 * rho
    return float(min(n, max(1.0, n / tau)))


METRICS = ("com_horizontal_mm", "com_vertical_mm", "com_angle_deg", "repose_angle_deg")


def summarise(per_frame, times, opts, source_kind, frame):
    out = {"source": opts.input, "format": source_kind, "frames": len(per_frame),
           "start_s": opts.start, "t_first_s": times[0] if times else None,
           "t_last_s": times[-1] if times else None}
    for m in METRICS:
        vals = np.array([p[m] for p in per_frame], dtype=float)
        vals = vals[np.isfinite(vals)]
        out[m] = float(vals.mean()) if len(vals) else None
        out[m + "_std"] = float(vals.std(ddof=1)) if len(vals) > 1 else None
        out[m + "_neff"] = effective_frames(vals) if len(vals) else None
    out["tablets_mean"] = float(np.mean([p["tablets"] for p in per_frame])) if per_frame else None
    out["surface_points_mean"] = float(np.mean([p["surface_points"] for p in per_frame])) if per_frame else None
    out["convention"] = (
        "h = up x axis, wall rises on +h; axis %s gravity %s -> h = %s. LIGGGHTS "
        "'fix move/mesh rotate axis 1 0 0 period 3' = right-handed about +x -> h=+y; "
        "pancoat (+z, gravity -y) -> h=+x. com_angle from downward vertical, + towards +h; "
        "repose angle + when the surface rises towards +h."
        % (opts.axis, opts.gravity, vec_name(frame.h)))
    out["surface_params"] = {"bin_mm": opts.bin_mm, "slice_mm": opts.slice_mm,
                             "end_trim_mm": opts.end_trim_mm, "wall_margin_mm": opts.wall_margin_mm,
                             "radius_mm": opts.radius_mm, "length_mm": opts.length_mm}
    return out


def vec_name(v):
    i = int(np.argmax(np.abs(v)))
    return ("+" if v[i] > 0 else "-") + "xyz"[i]


def detect_kind(path):
    with open_text(path) as f:
        for line in f:
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            return "liggghts" if line.startswith("ITEM:") else "csv"
    raise ValueError("%s: file is empty" % path)


def build_parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="See the module docstring / validation/README.md for definitions.")
    p.add_argument("input", help="LIGGGHTS dump (.gz ok) or pancoat CSV")
    p.add_argument("--format", choices=("auto", "liggghts", "csv"), default="auto")
    p.add_argument("--axis", default=None,
                   help="drum axis with rotation sense (right-hand rule): default +x for a "
                        "LIGGGHTS dump, +z for a CSV; write --axis=-x (with =) for a minus sign")
    p.add_argument("--gravity", default=None, help="gravity direction: default -z (dump), -y (CSV); write --gravity=-z (with =)")
    p.add_argument("--dt", type=float, default=1.0e-5, help="LIGGGHTS timestep in s (time = step*dt)")
    p.add_argument("--start", type=float, default=1.0, help="first frame time used, s")
    p.add_argument("--end", type=float, default=float("inf"), help="last frame time used, s")
    p.add_argument("--radius-mm", type=float, default=35.8)
    p.add_argument("--length-mm", type=float, default=150.0)
    p.add_argument("--bin-mm", type=float, default=4.0, help="horizontal surface bin width")
    p.add_argument("--slice-mm", type=float, default=10.0, help="axial slice width for the surface")
    p.add_argument("--end-trim-mm", type=float, default=10.0, help="ignore tablets this close to the end walls")
    p.add_argument("--wall-margin-mm", type=float, default=6.0,
                   help="drop surface points whose centre is within this of the drum wall")
    p.add_argument("--per-frame", default=None, help="also write per-frame metrics to this CSV file")
    return p


def main(argv=None):
    opts = build_parser().parse_args(argv)
    try:
        kind = detect_kind(opts.input) if opts.format == "auto" else opts.format
        if opts.axis is None:
            opts.axis = "+x" if kind == "liggghts" else "+z"
        if opts.gravity is None:
            opts.gravity = "-z" if kind == "liggghts" else "-y"
        frame = Frame(opts.axis, opts.gravity)
        frames = (read_liggghts_frames(opts.input, opts.dt, opts.start) if kind == "liggghts"
                  else read_csv_frames(opts.input, opts.start))
        per_frame, times = [], []
        for t, centres in frames:
            if t > opts.end + 1e-9:
                break
            per_frame.append(frame_metrics(centres, frame, opts))
            times.append(t)
    except (OSError, ValueError) as e:
        print("bed_metrics.py: error: %s" % e, file=sys.stderr)
        return 2
    if not per_frame:
        print("bed_metrics.py: error: %s has no frames with time >= %g s (use --start, or --dt "
              "for a dump)" % (opts.input, opts.start), file=sys.stderr)
        return 2
    if opts.per_frame:
        with open(opts.per_frame, "w") as f:
            f.write("time_s," + ",".join(METRICS) + ",surface_points,tablets\n")
            for t, p in zip(times, per_frame):
                f.write("%.6g," % t + ",".join("%.6g" % p[m] for m in METRICS)
                        + ",%d,%d\n" % (p["surface_points"], p["tablets"]))
    json.dump(summarise(per_frame, times, opts, kind, frame), sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
