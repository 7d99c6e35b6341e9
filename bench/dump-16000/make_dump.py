#!/usr/bin/env python3
"""A production-size per-sphere LIGGGHTS dump from a pancoat trajectory.

Reads a pancoat CSV trajectory (`pancoat trajectory convert X.pctraj X.csv`),
places COPIES copies of its bed side by side along the pan axis (z), each
shifted by the pan's length, and writes every tablet as the 7 spheres of the
clump template at its pose: `ITEM: ATOMS id mol x y z`, one snapshot per frame,
step = time / TIMESTEP, gzip-compressed.

usage: make_dump.py TRAJECTORY.csv TEMPLATE COPIES PAN_LENGTH_M OUT.dump.gz
"""
import gzip
import sys

import numpy as np

TIMESTEP_S = 1e-5


def rotate(q, v):
    """Rotates the vectors v (n x 3) by the unit quaternions q (n x 4, w x y z)."""
    w, u = q[:, :1], q[:, 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def main():
    csv_path, template_path, copies, pan_length_m, out_path = sys.argv[1:6]
    copies, pan_length_m = int(copies), float(pan_length_m)
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    template = np.array(
        [[float(x) for x in line.split()[:3]] for line in open(template_path)
         if line.strip() and not line.startswith("#")]
    )
    times = np.unique(data["time"])
    with gzip.open(out_path, "wt", compresslevel=3) as out:
        for time_s in times:
            rows = data[data["time"] == time_s]
            rows = rows[np.argsort(rows["tablet"])]
            centre = np.column_stack([rows["x"], rows["y"], rows["z"]])
            quat = np.column_stack([rows["qw"], rows["qx"], rows["qy"], rows["qz"]])
            tablets = len(rows)
            blocks = []
            for copy in range(copies):
                shift = np.array([0.0, 0.0, (copy - (copies - 1) / 2.0) * pan_length_m])
                for k, offset in enumerate(template):
                    spheres = centre + shift + rotate(quat, np.tile(offset, (tablets, 1)))
                    mol = copy * tablets + np.arange(tablets) + 1
                    ids = (mol - 1) * len(template) + k + 1
                    blocks.append(np.column_stack([ids, mol, spheres]))
            atoms = np.vstack(blocks)
            atoms = atoms[np.argsort(atoms[:, 0])]
            half = copies * pan_length_m / 2.0 + 0.01
            out.write(f"ITEM: TIMESTEP\n{round(time_s / TIMESTEP_S)}\n")
            out.write(f"ITEM: NUMBER OF ATOMS\n{len(atoms)}\n")
            out.write(f"ITEM: BOX BOUNDS ff ff ff\n-0.04 0.04\n-0.04 0.04\n{-half} {half}\n")
            out.write("ITEM: ATOMS id mol x y z\n")
            np.savetxt(out, atoms, fmt=["%d", "%d", "%.9e", "%.9e", "%.9e"])
    print(f"wrote {out_path}: {len(times)} snapshots of {copies * tablets} tablets")


if __name__ == "__main__":
    main()
