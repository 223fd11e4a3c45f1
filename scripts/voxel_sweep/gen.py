#!/usr/bin/env python3
"""Segmentation-style contour stacks of analytic solids, contoured on a pixel grid.

Usage: gen.py OUTDIR [NAME-FILTER]  -> OUTDIR/cases/*.slc and OUTDIR/manifest.json

Each solid is an implicit function f (f < 0 inside) in local units (extent about 1),
scaled to SIZE mm, turned (about z, and tilted) and placed at CENTRE, then cut by planes
z = const spaced DZ and contoured on an axis-aligned pixel grid of pitch PX (like a CT or
MRI segmentation).  Contour kinds:
  st   staircase: the boundary of the set of pixels whose centre is inside (4-connected;
       a diagonal pinch, where two pixels meet only at a corner, is cut by a chamfer of
       0.1 pixel on each side so that contours neither touch nor cross), every pixel
       corner kept (runs of collinear points)
  stn  the same with the collinear points removed
  ms   smooth marching squares: f linearly interpolated on the grid edges, saddles decided
       by f at the cell centre
  mb   marching squares of the binary mask at level 1/2 (edge midpoints: 45-degree and
       axis-aligned runs of collinear points, as skimage.measure.find_contours gives on a
       mask), foreground 4-connected at saddles
  mbn  the same with the collinear points removed
The manifest has one entry a case: name, path, shells (the solid's topology as
[[genus, is_cavity], ...]), exp (= shells when every feature of the solid spans at least
3 pixels and 3 slice spacings, else null: then only crashes and mesh checks are judged;
plus one genus-0 shell for each small island that overlaps nothing on the adjacent levels,
`isolated_islands`, of which `touching_islands` come within 0.05 pixel of a region there
in projection and may or may not be shells of their own: they are not in exp, and the judge
allows up to that many extra genus-0 shells), and the parameters.  Needs numpy.
"""
import json, math, os, sys
import numpy as np

SIZE = 60.0                       # mm for one local unit
CENTRE = (12.3, -40.7, 100.0)     # mm, the solid's centre in the scanner frame
BOUND = 0.62                      # local radius containing every solid
CHAMFER = 0.1                     # pixels

# ---------------------------------------------------------------- implicit solids
def length(*a):
    return np.sqrt(sum(x * x for x in a))

def sphere(x, y, z, r=0.5, c=(0, 0, 0)):
    return length(x - c[0], y - c[1], z - c[2]) - r

def capsule(x, y, z, a, b, r):
    ax, ay, az = a; bx, by, bz = b
    dx, dy, dz = bx - ax, by - ay, bz - az
    L2 = dx * dx + dy * dy + dz * dz
    t = np.clip(((x - ax) * dx + (y - ay) * dy + (z - az) * dz) / L2, 0.0, 1.0)
    return length(x - ax - t * dx, y - ay - t * dy, z - az - t * dz) - r

def torus(x, y, z, R, r):      # axis z
    return length(length(x, y) - R, z) - r

def line_dist(x, y, z, d):     # distance to the line through 0 along unit d
    t = x * d[0] + y * d[1] + z * d[2]
    return length(x - t * d[0], y - t * d[1], z - t * d[2])

def ellipsoid(x, y, z, a, b, c):
    m = min(a, b, c)
    return (length(x / a, y / b, z / c) - 1.0) * m

def cyl_z(x, y, z, r, z0, z1):  # solid capped cylinder
    return np.maximum(length(x, y) - r, np.maximum(z0 - z, z - z1))

S2 = math.sqrt(0.5)
# name: (f, topology, features (local sizes every one of which must span >= 3 px and
#        >= 3 slice spacings for the topology to be expected))
SHAPES = {
    'sphere': (lambda x, y, z: sphere(x, y, z), [[0, False]], [1.0]),
    'ellipsoid': (lambda x, y, z: ellipsoid(x, y, z, 0.5, 0.34, 0.26), [[0, False]], [0.52]),
    'torus_flat': (lambda x, y, z: torus(x, y, z, 0.32, 0.16), [[1, False]], [0.32, 0.32]),
    'torus_stand': (lambda x, y, z: torus(x, z, y, 0.32, 0.16), [[1, False]], [0.32, 0.32]),
    'spheres2': (lambda x, y, z: np.minimum(sphere(x, y, z, 0.3, (-0.24, 0, 0)),
                                            sphere(x, y, z, 0.3, (0.24, 0, 0))),
                 [[0, False]], [0.12]),
    'y_cyl': (lambda x, y, z: np.minimum(np.minimum(
                  capsule(x, y, z, (-0.3, 0, -0.42), (0, 0, 0.05), 0.12),
                  capsule(x, y, z, (0.3, 0, -0.42), (0, 0, 0.05), 0.12)),
                  capsule(x, y, z, (0, 0, 0.05), (0, 0, 0.45), 0.12)),
              [[0, False]], [0.24]),
    'cup': (lambda x, y, z: np.maximum(cyl_z(x, y, z, 0.45, -0.4, 0.4),
                                       -np.maximum(length(x, y) - 0.3, -0.25 - z)),
            [[0, False]], [0.15]),
    'bowl': (lambda x, y, z: np.maximum(np.maximum(sphere(x, y, z, 0.5), 0.33 - length(x, y, z)),
                                        z - 0.15),
             [[0, False]], [0.17]),
    'hollow': (lambda x, y, z: np.maximum(sphere(x, y, z, 0.5), 0.32 - length(x, y, z)),
               [[0, False], [0, True]], [0.18]),
    'hollow_ball': (lambda x, y, z: np.minimum(
                        np.maximum(sphere(x, y, z, 0.5), 0.32 - length(x, y, z)),
                        sphere(x, y, z, 0.18)),
                    [[0, False], [0, True], [0, False]], [0.18, 0.14]),
    'tunnel_z': (lambda x, y, z: np.maximum(sphere(x, y, z), 0.15 - length(x, y)),
                 [[1, False]], [0.3]),
    'tunnel_x': (lambda x, y, z: np.maximum(sphere(x, y, z), 0.15 - length(y, z)),
                 [[1, False]], [0.3]),
    'tunnel_45': (lambda x, y, z: np.maximum(sphere(x, y, z), 0.15 - line_dist(x, y, z, (S2, 0, S2))),
                  [[1, False]], [0.3]),
    'tunnels2_z': (lambda x, y, z: np.maximum(np.maximum(ellipsoid(x, y, z, 0.5, 0.32, 0.3),
                                                         0.1 - length(x - 0.22, y)),
                                              0.1 - length(x + 0.22, y)),
                   [[2, False]], [0.2, 0.18]),
    'tunnels2_y': (lambda x, y, z: np.maximum(np.maximum(ellipsoid(x, y, z, 0.5, 0.3, 0.32),
                                                         0.1 - length(x - 0.22, z)),
                                              0.1 - length(x + 0.22, z)),
                   [[2, False]], [0.2, 0.18]),
    'torus2': (lambda x, y, z: np.minimum(torus(x - 0.22, y, z, 0.2, 0.08),
                                          torus(x + 0.22, y, z, 0.2, 0.08)),
               [[2, False]], [0.16, 0.24]),
}

# orientation variants: (z-rotation deg, tilt deg about the x axis, grid offset x, y (pixels),
# plane offset (spacings))
ORIENTS = {
    'a': (0.0, 0.0, 0.0, 0.0, 0.0),          # axis-aligned, centre on a grid node and a plane
    'o': (0.0, 0.0, 0.37, 0.61, 0.29),       # axis-aligned, offset by a fraction of a pixel
    'r': (17.3, 0.0, 0.13, 0.77, 0.53),      # turned about z
    't': (31.0, 11.0, 0.71, 0.23, 0.41),     # tilted a little and turned
    'T': (-8.0, 35.0, 0.44, 0.09, 0.67),     # tilted much
}
# (pixels across the solid's unit extent, slice spacing in pixels)
RES = [(10, 1.0), (12, 2.0), (15, 0.5), (24, 1.0), (24, 3.0), (40, 0.5), (40, 2.0),
       (60, 4.0), (80, 2.0), (100, 3.0), (150, 4.0), (200, 6.0)]
KINDS = ['st', 'stn', 'ms', 'mb', 'mbn']

def rot_matrix(rz, tilt):
    a, b = math.radians(rz), math.radians(tilt)
    Rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    Rx = np.array([[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]])
    return Rz @ Rx          # local -> world

# ---------------------------------------------------------------- contouring
def link(succ):
    """succ: dict key -> next key; returns the loops (lists of keys)."""
    loops, seen = [], set()
    for k0 in succ:
        if k0 in seen:
            continue
        loop, k = [], k0
        while k not in seen:
            seen.add(k); loop.append(k); k = succ[k]
        assert k == k0, 'open contour'
        loops.append(loop)
    return loops

def drop_collinear(pts_int):
    """pts_int: loop of exact (integer or half-integer) lattice points."""
    n = len(pts_int)
    out = []
    for i in range(n):
        a, b, c = pts_int[i - 1], pts_int[i], pts_int[(i + 1) % n]
        cr = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        if cr != 0:
            out.append(b)
    return out

def staircase(inside, collinear):
    """inside[i, j]: pixel (i, j) centre inside.  Returns loops of (corner-index x, y, pinch
    chamfer (din, dout) or None).  Corner (a, b) is at pixel-index position (a - 1/2, b - 1/2)."""
    nx, ny = inside.shape
    P = np.zeros((nx + 2, ny + 2), bool); P[1:-1, 1:-1] = inside
    I = P[1:-1, 1:-1]
    out = {}
    def add(mask, d0, d1):
        for i, j in zip(*np.nonzero(mask)):
            a = (int(i) + d0[0], int(j) + d0[1]); b = (int(i) + d1[0], int(j) + d1[1])
            out.setdefault(a, []).append(b)
    add(I & ~P[1:-1, :-2], (0, 0), (1, 0))     # bottom
    add(I & ~P[2:, 1:-1], (1, 0), (1, 1))      # right
    add(I & ~P[1:-1, 2:], (1, 1), (0, 1))      # top
    add(I & ~P[:-2, 1:-1], (0, 1), (0, 0))     # left
    # directed edges -> successor of each edge (edge = (a, b))
    succ = {}
    for a, bs in out.items():
        for b in bs:
            nxt = out[b]
            if len(nxt) == 1:
                succ[(a, b)] = (b, nxt[0])
            else:   # pinch: turn left (hug the same pixel)
                din = (b[0] - a[0], b[1] - a[1])
                for c in nxt:
                    dout = (c[0] - b[0], c[1] - b[1])
                    if din[0] * dout[1] - din[1] * dout[0] > 0:
                        succ[(a, b)] = (b, c)
    loops = []
    for lp in link(succ):
        pts = [e[1] for e in lp]                  # end vertex of each edge, in order
        n = len(pts)
        pinch = [len(out[p]) > 1 for p in pts]
        res = []
        for k in range(n):
            p, q, r = pts[k - 1], pts[k], pts[(k + 1) % n]
            din = (q[0] - p[0], q[1] - p[1]); dout = (r[0] - q[0], r[1] - q[1])
            if pinch[k]:
                res.append((q[0] - CHAMFER * din[0], q[1] - CHAMFER * din[1]))
                res.append((q[0] + CHAMFER * dout[0], q[1] + CHAMFER * dout[1]))
            elif collinear or din[0] * dout[1] - din[1] * dout[0] != 0:
                res.append((q[0], q[1]))
        loops.append([(x - 0.5, y - 0.5) for x, y in res])
    return loops

def marching(F, C, collinear=True, binary=False):
    """F[i, j]: values at pixel centres (grid nodes); C[i, j]: value at the centre of cell
    (i, j) (nodes i..i+1, j..j+1), or None for 'separate'.  Returns loops in pixel-index
    coordinates."""
    ins = F < 0
    c0 = ins[:-1, :-1]; c1 = ins[1:, :-1]; c2 = ins[1:, 1:]; c3 = ins[:-1, 1:]
    code = c0 * 1 + c1 * 2 + c2 * 4 + c3 * 8
    cells = np.nonzero((code != 0) & (code != 15))
    succ = {}
    def ekey(i, j, k):
        return [('h', i, j), ('v', i + 1, j), ('h', i, j + 1), ('v', i, j)][k]
    for i, j in zip(*cells):
        i = int(i); j = int(j)
        cs = [bool(ins[i, j]), bool(ins[i + 1, j]), bool(ins[i + 1, j + 1]), bool(ins[i, j + 1])]
        A = [k for k in range(4) if cs[k] and not cs[(k + 1) % 4]]
        B = [k for k in range(4) if not cs[k] and cs[(k + 1) % 4]]
        if len(A) == 1:
            succ[ekey(i, j, A[0])] = ekey(i, j, B[0])
        else:
            joined = (C is not None) and (C[i, j] < 0)
            for k in A:
                succ[ekey(i, j, k)] = ekey(i, j, (k + 1) % 4 if joined else (k - 1) % 4)
    loops = []
    for lp in link(succ):
        pts = []
        for t, i, j in lp:
            a = (i, j); b = (i + 1, j) if t == 'h' else (i, j + 1)
            if binary:
                s = 0.5
            else:
                fa, fb = F[a], F[b]
                s = min(max(fa / (fa - fb), 1e-3), 1 - 1e-3)
            pts.append((a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])))
        if binary and not collinear:
            pts = [(x / 2, y / 2) for x, y in drop_collinear([(round(2 * x), round(2 * y)) for x, y in pts])]
        loops.append(pts)
    return loops

# ---------------------------------------------------------------- cases
def features_ok(feats, px, dz):
    return all(f * SIZE >= 3 * px - 1e-9 and f * SIZE >= 3 * dz - 1e-9 for f in feats)

def make_case(shape, kind, ori, n, dzpx):
    f, topo, feats = SHAPES[shape]
    rz, tilt, ox, oy, oz = ORIENTS[ori]
    Rm = rot_matrix(rz, tilt); Rinv = Rm.T
    px = SIZE / n; dz = dzpx * px
    cx, cy, cz = CENTRE
    half = int(math.ceil(BOUND * SIZE / px)) + 3
    idx = np.arange(-half, half + 1)
    xs = cx + (idx + ox) * px; ys = cy + (idx + oy) * px
    X, Y = np.meshgrid(xs, ys, indexing='ij')
    Xc, Yc = X[:-1, :-1] + px / 2, Y[:-1, :-1] + px / 2
    kz = int(math.ceil(BOUND * SIZE / dz)) + 1
    levels = []
    def ev(Xw, Yw, z):
        dx = (Xw - cx) / SIZE; dy = (Yw - cy) / SIZE; dzz = (z - cz) / SIZE
        lx = Rinv[0, 0] * dx + Rinv[0, 1] * dy + Rinv[0, 2] * dzz
        ly = Rinv[1, 0] * dx + Rinv[1, 1] * dy + Rinv[1, 2] * dzz
        lz = Rinv[2, 0] * dx + Rinv[2, 1] * dy + Rinv[2, 2] * dzz
        return f(lx, ly, lz)
    for k in range(-kz, kz + 1):
        z = cz + (k + oz) * dz
        F = ev(X, Y, z)
        if not (F < 0).any():
            continue
        if kind in ('st', 'stn'):
            loops = staircase(F < 0, kind == 'st')
        elif kind == 'ms':
            loops = marching(F, ev(Xc, Yc, z))
        else:
            B = np.where(F < 0, -1.0, 1.0)
            loops = marching(B, None, collinear=(kind == 'mb'), binary=True)
        # pixel-index -> mm
        loops = [[(cx + (-half + i + ox) * px, cy + (-half + j + oy) * px) for i, j in lp]
                 for lp in loops]
        levels.append((z, loops))
    return levels, topo, feats, px, dz

def poly_area(c):
    P = np.asarray(c); Q = np.roll(P, -1, axis=0)
    return abs(float(np.sum(P[:, 0] * Q[:, 1] - Q[:, 0] * P[:, 1]))) / 2

def in_contours(px_, py_, cs):
    """even-odd: sample points inside the region bounded by the contours cs."""
    k = np.zeros(px_.shape, bool)
    for c in cs:
        P = np.asarray(c); Q = np.roll(P, -1, axis=0)
        for (x0, y0), (x1, y1) in zip(P, Q):
            if y0 == y1:
                continue
            m = (y0 > py_) != (y1 > py_)
            if m.any():
                k[m] ^= px_[m] < x0 + (py_[m] - y0) * (x1 - x0) / (y1 - y0)
    return k

def bbox(c):
    xs = [p[0] for p in c]; ys = [p[1] for p in c]
    return min(xs), min(ys), max(xs), max(ys)

def isolated_islands(levels, px, small=20.0, thr=0.1):
    """Small regions (outer contours of area < `small` px^2, holes of their own aside) that,
    alone or with other small regions they overlap on the adjacent levels, overlap no large
    region there by at least `thr` of the smaller area: each such group is a shell of its own
    (the PSM caps a region that maps to nothing; it is not joined to the body).  Returns
    the number of such groups, and how many of them come within 0.05 pixel of a region of an
    adjacent level (touching it in projection: whether the PSM joins those or caps them is not
    clear-cut, so each of them may or may not be a shell of its own)."""
    info = []          # per level: list of (contour, bbox, area, depth)
    for z, loops in levels:
        bbs = [bbox(c) for c in loops]
        li = []
        for a, c in enumerate(loops):
            x, y = c[0]
            d = 0
            for b, e in enumerate(loops):
                if b != a and bbs[b][0] <= x <= bbs[b][2] and bbs[b][1] <= y <= bbs[b][3]:
                    d += bool(in_contours(np.array([x]), np.array([y]), [e])[0])
            li.append((c, bbs[a], poly_area(c), d))
        info.append(li)
    smalls = [(k, a) for k, li in enumerate(info) for a, (c, bb, ar, d) in enumerate(li)
              if d % 2 == 0 and ar < small * px * px]
    par = {s: s for s in smalls}
    def find(s):
        while par[s] != s:
            par[s] = par[par[s]]; s = par[s]
        return s
    attached = set(); touching = set()
    m = 0.05 * px
    for k, a in smalls:
        c, bb, ar, d = info[k][a]
        n = 24
        gx = np.linspace(bb[0], bb[2], n + 2)[1:-1]; gy = np.linspace(bb[1], bb[3], n + 2)[1:-1]
        X, Y = np.meshgrid(gx, gy); X = X.ravel(); Y = Y.ravel()
        # a margin of 0.05 pixel around the bounding box: does a neighbour's region come that close?
        Xm, Ym = np.meshgrid(np.linspace(bb[0] - m, bb[2] + m, n + 3), np.linspace(bb[1] - m, bb[3] + m, n + 3))
        Xm = Xm.ravel(); Ym = Ym.ravel()
        ring = (Xm < bb[0]) | (Xm > bb[2]) | (Ym < bb[1]) | (Ym > bb[3])
        Xm, Ym = Xm[ring], Ym[ring]
        inA = in_contours(X, Y, [c])
        X, Y = X[inA], Y[inA]
        cell = (bb[2] - bb[0]) * (bb[3] - bb[1]) / (n * n)
        for j in (k - 1, k + 1):
            if not 0 <= j < len(info):
                continue
            for b, (e, eb, ear, ed) in enumerate(info[j]):
                if ed % 2 or eb[2] < bb[0] or eb[0] > bb[2] or eb[3] < bb[1] or eb[1] > bb[3]:
                    continue
                # the region of outer contour e: inside e and inside none of the holes directly in it
                holes = [h for h, hb, ha, hd in info[j] if hd == ed + 1 and hb[0] >= eb[0] and hb[2] <= eb[2]
                         and hb[1] >= eb[1] and hb[3] <= eb[3]]
                inB = in_contours(X, Y, [e] + holes)
                ov = float(inB.sum()) * cell
                if in_contours(Xm, Ym, [e] + holes).any():
                    touching.add((k, a))
                if ov >= thr * min(ar, ear):
                    if (j, b) in par:
                        par[find((j, b))] = find((k, a))
                    else:
                        attached.add((k, a))
    groups = {}
    for s in smalls:
        groups.setdefault(find(s), []).append(s)
    iso = [g for g in groups.values() if not any(s in attached for s in g)]
    return len(iso), sum(1 for g in iso if any(s in touching for s in g))

def write_slc(path, levels):
    with open(path, 'w') as fh:
        fh.write('SLC 0\nS %d\n' % len(levels))
        for z, loops in levels:
            fh.write('v %d z %r\n' % (sum(len(l) for l in loops), float(z)))
            for lp in loops:
                fh.write('{\n')
                for x, y in lp:
                    fh.write('%r %r\n' % (float(x), float(y)))
                fh.write('}\n')

def all_cases():
    """(shape, kind, orient, n, dzpx): every shape x kind x resolution, each in two of
    the five orientations (cycled so that every pair is covered)."""
    ol = list(ORIENTS)
    out = []
    for si, shape in enumerate(SHAPES):
        for ki, kind in enumerate(KINDS):
            for ri, (n, dzpx) in enumerate(RES):
                for o in (ol[(ri + ki + si) % 5], ol[(ri + ki + si + 2) % 5]):
                    out.append((shape, kind, o, n, dzpx))
    return out

def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else '/tmp/vsweep'
    filt = sys.argv[2] if len(sys.argv) > 2 else ''
    cdir = os.path.join(outdir, 'cases'); os.makedirs(cdir, exist_ok=True)
    man = []; dropped = []
    for shape, kind, o, n, dzpx in all_cases():
        name = f'{shape}_{kind}_{o}_n{n}_dz{dzpx:g}'
        if filt not in name:
            continue
        levels, topo, feats, px, dz = make_case(shape, kind, o, n, dzpx)
        if len(levels) < 2:      # the PSM rightly refuses a single level
            dropped.append(name)
            continue
        path = os.path.join(cdir, name + '.slc')
        write_slc(path, levels)
        npts = sum(len(l) for _, ls in levels for l in ls)
        ncont = sum(len(ls) for _, ls in levels)
        iso, touch = isolated_islands(levels, px)
        ok = features_ok(feats, px, dz)
        man.append(dict(name=name, path=path, shells=topo,
                        exp=(topo + [[0, False]] * (iso - touch)) if ok else None, isolated_islands=iso,
                        touching_islands=touch,
                        shape=shape, kind=kind, orient=o, px_across=n, dz_px=dzpx,
                        px_mm=px, dz_mm=dz, levels=len(levels), contours=ncont, points=npts))
    with open(os.path.join(outdir, 'manifest.json'), 'w') as fh:
        json.dump(man, fh, indent=0)
    print(len(man), 'cases,', sum(1 for m in man if m['exp'] is not None), 'with an expected topology,',
          sum(m['points'] for m in man), 'points;', len(dropped), 'dropped (one level only):',
          ' '.join(dropped))

if __name__ == '__main__':
    main()
