#!/usr/bin/env python3
"""Regenerates the ISM fixtures of this folder (SLC 1 files). Run: python3 make_fixtures.py

Both are rebuilt from the descriptions in the thesis, chapter 10 (the original files are not
published):
  branching_pipe.slc  §10.1: 9 planar contours on 4 parallel planes, inter-plane distance 5,
                      92 contour points in total (1 -> 2 -> 3 -> 3 contours, a branching vein).
  tamarind.slc        §10.1: 5 planar contours on orthogonal planes, 3 parallel to XY, one to
                      XZ, one to YZ, 57 contour points in total (a constricted pod along z).
Coordinates are printed with 6 decimals; the files, not this script, are the fixtures.
"""
import math

def circle(cx, cy, r, n, z, phase=0.0):
    return [(cx + r * math.cos(phase + 2 * math.pi * i / n),
             cy + r * math.sin(phase + 2 * math.pi * i / n), z) for i in range(n)]

def write(path, slices, header):
    with open(path, "w") as f:
        f.write("SLC 1\n")
        f.write("S %d\n" % len(slices))
        for origin, normal, contours in slices:
            f.write("v %d\n" % sum(len(c) for c in contours))
            f.write("o %.6f %.6f %.6f\n" % origin)
            f.write("n %.6f %.6f %.6f\n" % normal)
            for c in contours:
                f.write("{\n")
                for p in c:
                    f.write("%.6f %.6f %.6f\n" % p)
                f.write("}\n")

# Branching pipe: z = 0, 5, 10, 15.
pipe = [
    ((0, 0, 0), (0, 0, 1), [circle(0, 0, 3.0, 16, 0.0)]),
    ((0, 0, 5), (0, 0, 1), [circle(-2.5, 0, 1.8, 12, 5.0), circle(2.5, 0, 1.8, 12, 5.0)]),
    ((0, 0, 10), (0, 0, 1), [circle(-4.5, 0, 1.5, 9, 10.0), circle(0, 0, 1.2, 9, 10.0),
                             circle(4.5, 0, 1.5, 9, 10.0)]),
    ((0, 0, 15), (0, 0, 1), [circle(-5.5, 0, 1.5, 8, 15.0), circle(0, 0, 1.2, 9, 15.0),
                             circle(5.5, 0, 1.5, 8, 15.0)]),
]
assert sum(len(c) for _, _, cs in pipe for c in cs) == 92
write("branching_pipe.slc", pipe, "")

# Tamarind: radius profile w(z) on z in [-6, 6], semi-axes 1.2 w (x) and 0.9 w (y).
def w(z):
    return math.sqrt(max(0.0, 1 - (z / 6.0) ** 2)) * (1 + 0.15 * math.cos(1.5 * z))

def section(z, n):
    return [(1.2 * w(z) * math.cos(2 * math.pi * i / n), 0.9 * w(z) * math.sin(2 * math.pi * i / n), z)
            for i in range(n)]

def profile(axis_scale, n, plane):
    # closed outline: down one side, up the other, through both tips
    pts = []
    half = n // 2
    for i in range(half + 1):
        z = -6 + 12 * i / half
        pts.append((axis_scale * w(z), z))
    for i in range(half - 1, 0, -1):
        z = -6 + 12 * i / half
        pts.append((-axis_scale * w(z), z))
    if plane == "xz":
        return [(a, 0.0, z) for a, z in pts]
    return [(0.0, a, z) for a, z in pts]

tam = [
    ((0, 0, -3.5), (0, 0, 1), [section(-3.5, 9)]),
    ((0, 0, 0.5), (0, 0, 1), [section(0.5, 11)]),
    ((0, 0, 3.5), (0, 0, 1), [section(3.5, 9)]),
    ((0, 0, 0), (0, 1, 0), [profile(1.2, 14, "xz")]),
    ((0, 0, 0), (1, 0, 0), [profile(0.9, 14, "yz")]),
]
n_tam = sum(len(c) for _, _, cs in tam for c in cs)
assert n_tam == 57, n_tam
write("tamarind.slc", tam, "")
