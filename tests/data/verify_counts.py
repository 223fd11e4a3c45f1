#!/usr/bin/env python3
"""Independent counts for the reader tests (tests/io_contours.rs): plain token counting for
SLC and .contour, pydicom for RTSTRUCT, float ray casting for nesting depths. Not part of the
crate; run `pip install pydicom && python3 tests/data/verify_counts.py` to reproduce the
numbers asserted in the tests."""
import os, re, sys
here = os.path.dirname(os.path.abspath(__file__))

def slc(path):
    toks = re.findall(r"[{}]|[^\s{}]+", open(path).read())
    i = 0
    mode = 0
    if toks[0].upper() == "SLC":
        mode = int(toks[1]); i = 2
    assert toks[i].upper() == "S"; ns = int(toks[i + 1]); i += 2
    dim = 2 if mode == 0 else 3
    out = []
    for _ in range(ns):
        assert toks[i].lower() == "v"; nv = int(toks[i + 1]); i += 2
        i += 2 if mode == 0 else 8
        sizes = []
        while sum(sizes) < nv:
            assert toks[i] == "{"; j = toks.index("}", i)
            sizes.append((j - i - 1) // dim); i = j + 1
        out.append(sizes)
    return out

def contour(path, material):
    toks = open(path).read().split()
    i = 0; np_ = int(toks[0]); i = 1
    out = []
    for _ in range(np_):
        i += 4
        nv, ne = int(toks[i]), int(toks[i + 1]); i += 2 + 3 * nv
        edges = [tuple(map(int, toks[i + 4 * k:i + 4 * k + 4])) for k in range(ne)]; i += 4 * ne
        b = [(a, c) for a, c, m1, m2 in edges if (m1 == material) != (m2 == material)]
        # loops = connected components of the boundary graph (all degrees 2)
        adj = {}
        for a, c in b:
            adj.setdefault(a, []).append(c); adj.setdefault(c, []).append(a)
        assert all(len(v) == 2 for v in adj.values())
        seen = set(); sizes = []
        for s in adj:
            if s in seen: continue
            stack = [s]; n = 0
            while stack:
                v = stack.pop()
                if v in seen: continue
                seen.add(v); n += 1; stack += adj[v]
            sizes.append(n)
        out.append((nv, ne, sorted(sizes)))
    return out

def inside(q, poly):
    x, y = q; c = False
    for (ax, ay), (bx, by) in zip(poly, poly[1:] + poly[:1]):
        if (ay > y) != (by > y) and x < ax + (y - ay) * (bx - ax) / (by - ay):
            c = not c
    return c

def rt(path):
    import pydicom
    ds = pydicom.dcmread(path, force=True)
    names = {r.ROINumber: r.ROIName for r in ds.StructureSetROISequence}
    res = {}
    for rc in ds.ROIContourSequence:
        cs = list(getattr(rc, "ContourSequence", []))
        levels = {}
        for c in cs:
            d = [float(v) for v in c.ContourData]
            levels.setdefault(d[2], []).append([(d[k], d[k + 1]) for k in range(0, len(d), 3)])
        per = []
        for z in sorted(levels):
            polys = levels[z]
            depth = [sum(inside(p[0], o) for o in polys if o is not p) for p in polys]
            per.append((len(polys), sum(1 for d in depth if d % 2 == 0), sum(1 for d in depth if d % 2 == 1)))
        res[names[rc.ReferencedROINumber]] = dict(
            contours=len(cs), points=sum(int(c.NumberOfContourPoints) for c in cs),
            types=sorted(set(c.ContourGeometricType for c in cs)), levels=len(per),
            holes=sum(h for _, _, h in per), max_per_level=max((n for n, _, _ in per), default=0),
            outer_changes=sum(1 for a, b in zip(per, per[1:]) if a[1] != b[1]),
            count_changes=sum(1 for a, b in zip(per, per[1:]) if a[0] != b[0]))
    return len(names), res

for f in ["pelvis1_2_3.slc", "blibli_parallele.slc", "blibli_non_parallele.slc"]:
    print(f, slc(os.path.join(here, "slc", f)))
print("Bermano m1", contour(os.path.join(here, "contour", "Bermano.contour"), 1))
for m in (0, 1, 2):
    print("ringc m%d" % m, contour(os.path.join(here, "contour", "ringc.contour"), m))
if "--no-dicom" not in sys.argv:
    for f in ["dicompyler_rtss.dcm", "pydicom_rtstruct.dcm"]:
        n, res = rt(os.path.join(here, "rtstruct", f))
        print(f, n, "ROIs")
        for k, v in res.items():
            print("  ", k, v)
