"""A baffled drum as LIGGGHTS cases and CAD exports give it, from the closed STL that
`pancoat pan build` writes: each baffle's face in the wall taken out (an open shell), the
low end's triangles turned to wind as the high end's, and the facets written one by one as an
ASCII STL (no shared vertices). pancoat's closed check refuses the result; it reads it as a
two-sided soup.

usage: python3 make_soup.py CLOSED.stl SOUP.stl RADIUS_MM LENGTH_MM
"""
import struct
import sys


def read_binary_stl(path):
    with open(path, "rb") as f:
        data = f.read()
    (count,) = struct.unpack_from("<I", data, 80)
    facets = []
    for k in range(count):
        values = struct.unpack_from("<12f", data, 84 + 50 * k)
        facets.append([values[3:6], values[6:9], values[9:12]])
    return facets


def main():
    closed, soup, radius_mm, length_mm = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    kept = []
    dropped = turned = 0
    for a, b, c in read_binary_stl(closed):
        centroid = [(a[i] + b[i] + c[i]) / 3.0 for i in range(3)]
        rho = (centroid[0] ** 2 + centroid[1] ** 2) ** 0.5
        if rho > radius_mm + 1e-3:
            dropped += 1  # a baffle's face sunk in the wall
            continue
        if centroid[2] < -0.5 * length_mm + 1e-3:
            a, b, c = a, c, b
            turned += 1
        kept.append((a, b, c))
    with open(soup, "w") as f:
        f.write("solid soup\n")
        for a, b, c in kept:
            f.write("facet normal 0 0 0\nouter loop\n")
            for v in (a, b, c):
                f.write(f"vertex {v[0]:.6f} {v[1]:.6f} {v[2]:.6f}\n")
            f.write("endloop\nendfacet\n")
        f.write("endsolid soup\n")
    print(f"make_soup.py: {len(kept)} facets, {dropped} dropped (baffle faces in the wall), {turned} turned (low end)")


if __name__ == "__main__":
    main()
