#!/usr/bin/env python3
"""A synthetic per-body dump of a production pan for the coating at scale: N tablets on a jittered
lattice (spacing 11 mm, enough for the biconvex tablet's 10.2 mm) filling the lower part of a drum
of length 2R, with R chosen so the bed fills about 35 % of the cross-section; every tablet turned
at random (seeded), the bed turned about the axis by 1 degree per frame (axis +z, gravity -y,
pancoat's frame, metres). Columns `id x y z quatw quati quatj quatk`, a frame every 0.05 s.
usage: make_dump.py N FRAMES OUT.dump   (prints the pan as R,L for `--pan R,L,RPM`)"""
import math, random, sys

n, frames, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
spacing = 0.011
radius = (n * spacing**3 / (0.35 * 2 * math.pi)) ** (1 / 3) + 2 * spacing
length = 2 * radius
random.seed(7)
sites = []
k_max = int((length / 2 - spacing) / spacing)
i_max = int((radius - spacing) / spacing)
for j in range(-i_max, i_max + 1):
    for i in range(-i_max, i_max + 1):
        x, y = i * spacing, j * spacing
        if math.hypot(x, y) > radius - spacing:
            continue
        for k in range(-k_max, k_max + 1):
            sites.append((y, abs(x), x, k * spacing))
sites.sort()
assert len(sites) >= n, (len(sites), n)
bed = [(x, y, z) for (y, _, x, z) in sites[:n]]

def quaternion():
    u1, u2, u3 = random.random(), random.random(), random.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    return (b * math.cos(2 * math.pi * u3), a * math.sin(2 * math.pi * u2),
            a * math.cos(2 * math.pi * u2), b * math.sin(2 * math.pi * u3))

with open(out, "w") as f:
    for frame in range(frames):
        turn = math.radians(frame)
        c, s = math.cos(turn), math.sin(turn)
        f.write(f"ITEM: TIMESTEP\n{frame * 2000}\nITEM: NUMBER OF ATOMS\n{n}\n")
        f.write(f"ITEM: BOX BOUNDS ff ff ff\n{-radius} {radius}\n{-radius} {radius}\n{-length/2} {length/2}\n")
        f.write("ITEM: ATOMS id x y z quatw quati quatj quatk\n")
        lines = []
        for t, (x, y, z) in enumerate(bed):
            jx, jy, jz = (random.uniform(-1e-3, 1e-3) for _ in range(3))
            w, qi, qj, qk = quaternion()
            lines.append(f"{t+1} {c*x - s*y + jx:.7f} {s*x + c*y + jy:.7f} {z + jz:.7f} {w:.7f} {qi:.7f} {qj:.7f} {qk:.7f}\n")
        f.write("".join(lines))
print(f"{radius:.4f},{length:.4f}")
