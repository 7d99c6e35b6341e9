#!/usr/bin/env python3
"""Turns a binary STL from pancoat's frame (pan axis +z, gravity -y) into the LIGGGHTS
anchor's frame (axis +x, gravity -z): LIGGGHTS (x, y, z) = pancoat (z, x, y), a proper
rotation, so normals keep their sense.  usage: stl_to_liggghts.py IN.stl OUT.stl"""
import struct
import sys

def main(src, dst):
    data = open(src, "rb").read()
    if len(data) < 84:
        sys.exit("%s: too short for a binary STL" % src)
    (count,) = struct.unpack_from("<I", data, 80)
    if len(data) < 84 + 50 * count:
        sys.exit("%s: %d triangles announced but the file is shorter (ASCII STL is not read here)" % (src, count))
    out = bytearray(b"pancoat pan, LIGGGHTS frame (x,y,z) = pancoat (z,x,y)".ljust(80, b" "))
    out += struct.pack("<I", count)
    for t in range(count):
        values = struct.unpack_from("<12fH", data, 84 + 50 * t)
        turned = []
        for k in range(4):
            x, y, z = values[3 * k: 3 * k + 3]
            turned += [z, x, y]
        out += struct.pack("<12fH", *turned, values[12])
    open(dst, "wb").write(bytes(out))

if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
