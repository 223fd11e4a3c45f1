#!/usr/bin/env python3
"""Smooth organic closed meshes of known topology, for the slice -> reconstruct probe.

Each case is an implicit field (inside: f < 0) on a regular grid, polygonised with
scikit-image's marching cubes (Lewiner), oriented outward, stripped of tiny components,
turned by a random rotation (seeded) and written as binary PLY. Its topology is then
verified: one (genus, is_cavity) pair per connected component, from the Euler
characteristic and the sign of the component's volume, compared with the intended one; a
case that does not match is retried with the next seed (up to MAX_TRIES) and otherwise
dropped. Then `delone check --json` is run on the mesh; a mesh it refuses is moved to
OUT_DIR/refused_meshes/, counted in the manifest ("check_refusals"), and the case is
retried with the next seed as well.

usage: gen.py [OUT_DIR]   (default /tmp/oprobe)
writes OUT_DIR/meshes/<name>.ply and OUT_DIR/manifest.json
env: DELONE_BIN (default /tmp/oprobe/delone), RES (grid cells along the longest side, 112)
"""
import json
import os
import subprocess
import sys
import time

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from skimage.measure import marching_cubes

DELONE = os.environ.get("DELONE_BIN", "/tmp/oprobe/delone")
RES = int(os.environ.get("RES", "112"))
MAX_TRIES = 6

# ----------------------------------------------------------------------------- fields
# Every field takes P, an (..., 3) array of points, and returns an (...) array; < 0 inside.


def length(v):
    return np.sqrt(np.sum(v * v, axis=-1))


def smin(a, b, k):
    """Polynomial smooth minimum (smooth union), blend radius k."""
    if k <= 0:
        return np.minimum(a, b)
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b * (1 - h) + a * h - k * h * (1 - h)


def smax(a, b, k):
    return -smin(-a, -b, k)


def rot_matrix(axis, angle):
    axis = np.asarray(axis, float)
    axis = axis / np.linalg.norm(axis)
    x, y, z = axis
    c, s = np.cos(angle), np.sin(angle)
    C = 1 - c
    return np.array(
        [
            [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
        ]
    )


def local(P, center=(0, 0, 0), R=None):
    """Coordinates of P in a frame at `center` turned by R (world = R @ local + center)."""
    Q = P - np.asarray(center, float)
    if R is not None:
        Q = Q @ R  # (R^T q) for row vectors
    return Q


def sd_sphere(P, c, r):
    return length(P - np.asarray(c, float)) - r


def sd_ellipsoid(P, c, radii, R=None):
    Q = local(P, c, R) / np.asarray(radii, float)
    return (length(Q) - 1.0) * min(radii)


def sd_torus(P, Rmaj, rmin, c=(0, 0, 0), R=None):
    Q = local(P, c, R)
    q = np.sqrt(Q[..., 0] ** 2 + Q[..., 1] ** 2) - Rmaj
    return np.sqrt(q * q + Q[..., 2] ** 2) - rmin


def sd_capsule(P, a, b, r):
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    pa = P - a
    ba = b - a
    h = np.clip((pa @ ba) / (ba @ ba), 0.0, 1.0)
    return length(pa - h[..., None] * ba) - r


def sd_tapered_capsule(P, a, b, ra, rb):
    """Capsule whose radius goes linearly from ra at a to rb at b (approximate SDF)."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    pa = P - a
    ba = b - a
    h = np.clip((pa @ ba) / (ba @ ba), 0.0, 1.0)
    return length(pa - h[..., None] * ba) - (ra + (rb - ra) * h)


def polyline_tube(P, pts, r, k=0.0):
    d = None
    for i in range(len(pts) - 1):
        di = sd_capsule(P, pts[i], pts[i + 1], r)
        d = di if d is None else (np.minimum(d, di) if k == 0 else smin(d, di, k))
    return d


class Noise:
    """Smooth random field: a sum of random Fourier modes with |w| in [wmin, wmax]."""

    def __init__(self, rng, n=10, wmin=1.5, wmax=4.0):
        d = rng.normal(size=(n, 3))
        d /= np.linalg.norm(d, axis=1)[:, None]
        self.w = d * rng.uniform(wmin, wmax, size=(n, 1))
        self.phi = rng.uniform(0, 2 * np.pi, size=n)
        a = rng.normal(size=n)
        self.a = a / np.sqrt(np.sum(a * a))  # unit energy: |field| rarely above ~1.5

    def __call__(self, P):
        return np.sin(P @ self.w.T + self.phi) @ self.a


# ----------------------------------------------------------------------------- shapes
# Each builder: (rng) -> (field, bbox_lo, bbox_hi, expected shells [(genus, cavity), ...])


def metaballs(rng):
    n = rng.integers(4, 8)
    c = [np.zeros(3)]
    for _ in range(n - 1):  # a random walk keeps the balls overlapping
        step = rng.normal(size=3)
        step = step / np.linalg.norm(step) * rng.uniform(0.35, 0.6)
        c.append(c[rng.integers(len(c))] + step)
    c = np.array(c)
    c -= c.mean(axis=0)
    s = rng.uniform(0.35, 0.55, size=n)
    w = rng.uniform(0.8, 1.2, size=n)

    def f(P):
        acc = 0.0
        for ci, si, wi in zip(c, s, w):
            acc = acc + wi * np.exp(-np.sum((P - ci) ** 2, axis=-1) / (si * si))
        return 0.35 - acc

    ext = np.abs(c).max() + 1.2 * s.max() + 0.3
    return f, -ext * np.ones(3), ext * np.ones(3), [(0, False)]


def star_blob(rng, amp=(0.15, 0.3), scale=(0.7, 1.4)):
    noise = Noise(rng, n=12, wmin=1.0, wmax=3.5)
    amp = rng.uniform(*amp)
    scale = rng.uniform(*scale, size=3)

    def f(P):
        Q = P / scale
        r = length(Q)
        u = Q / np.maximum(r, 1e-9)[..., None]
        return (r - (1.0 + amp * noise(u))) * scale.min()

    ext = scale * (1 + 2 * amp) + 0.15
    return f, -ext, ext, [(0, False)]


def noisy_torus(rng):
    Rmaj = rng.uniform(0.8, 1.1)
    rmin = rng.uniform(0.22, 0.4)
    noise = Noise(rng, n=10, wmin=1.5, wmax=4.0)
    amp = rng.uniform(0.04, 0.35) * rmin
    ell = rng.uniform(0.75, 1.0)  # elliptical path

    def f(P):
        Q = P.copy()
        Q[..., 1] = Q[..., 1] / ell
        return sd_torus(Q, Rmaj, rmin) + amp * noise(P)

    ext = np.array([Rmaj + rmin + 0.2, Rmaj * ell + rmin + 0.2, rmin + 0.2])
    return f, -ext, ext, [(1, False)]


def tori_union(rng, n, layout):
    Rmaj = rng.uniform(0.55, 0.7)
    rmin = rng.uniform(0.17, 0.24)
    noise = Noise(rng, n=8, wmin=1.5, wmax=3.5)
    amp = 0.2 * rmin
    if layout == "row":
        cs = [((i - (n - 1) / 2) * 1.7 * Rmaj, 0.0, 0.0) for i in range(n)]
    else:  # triangle of three
        cs = [
            (1.0 * Rmaj * np.cos(a), 1.0 * Rmaj * np.sin(a), 0.0)
            for a in (np.pi / 2, np.pi / 2 + 2 * np.pi / 3, np.pi / 2 + 4 * np.pi / 3)
        ]
        Rmaj *= 0.85
    tilts = [rot_matrix(rng.normal(size=3), rng.uniform(0, 0.25)) for _ in range(n)]

    def f(P):
        d = None
        for c, R in zip(cs, tilts):
            di = sd_torus(P, Rmaj, rmin, c, R)
            d = di if d is None else smin(d, di, 0.12)
        return d + amp * noise(P)

    cs = np.array(cs)
    ext = np.abs(cs).max(axis=0) + Rmaj + rmin + 0.35
    return f, -ext, ext, [(n, False)]


def genus2_row(rng):
    return tori_union(rng, 2, "row")


def genus3_row(rng):
    return tori_union(rng, 3, "row")


def genus5_ring(rng):
    # four tori on the corners of a square, each fused with its two neighbours near the
    # rim: the four ring holes plus the hole in the middle, genus 5
    Rmaj = rng.uniform(0.5, 0.6)
    rmin = rng.uniform(0.12, 0.15)
    noise = Noise(rng, n=8, wmin=1.5, wmax=3.5)
    d = 1.2 * (Rmaj + rmin)
    cs = [(d * np.cos(a), d * np.sin(a), 0.0) for a in np.arange(4) * np.pi / 2 + np.pi / 4]
    tilts = [rot_matrix(rng.normal(size=3), rng.uniform(0, 0.15)) for _ in range(4)]

    def f(P):
        out = None
        for c, R in zip(cs, tilts):
            di = sd_torus(P, Rmaj, rmin, c, R)
            out = di if out is None else smin(out, di, 0.08)
        return out + 0.15 * rmin * noise(P)

    e = d / np.sqrt(2) + Rmaj + rmin + 0.3
    ext = np.array([e, e, Rmaj * 0.3 + rmin + 0.3])
    return f, -ext, ext, [(5, False)]


def pretzel_implicit(rng):
    """Classic genus-2 implicit ((x(x-1)^2(x-2)+y^2)^2 + z^2 - eps), smoothed and scaled."""
    eps = rng.uniform(0.025, 0.04)
    sx = 1.0

    def f(P):
        x = P[..., 0] + 1.0
        y = P[..., 1] * 1.1
        z = P[..., 2]
        g = (x * (x - 1) ** 2 * (x - 2) + y * y) ** 2 + z * z - eps
        return g

    ext = np.array([1.3, 0.9, 0.5]) * sx
    return f, -ext, ext, [(2, False)]


def sphere_two_handles(rng):
    noise = Noise(rng, n=8)
    R0 = 0.7
    a2 = rng.uniform(0.8, 1.1) * np.pi

    def f(P):
        d = sd_sphere(P, (0, 0, 0), R0)
        for a in (0.0, a2):
            radial = np.array([np.cos(a), np.sin(a), 0.0])
            tangent = np.array([-np.sin(a), np.cos(a), 0.0])
            # a ring in the plane of `radial` and z, centred off the ball: its inner half
            # sinks into the ball, so it is a handle
            R = np.column_stack([[0, 0, 1.0], radial, tangent])
            d = smin(d, sd_torus(P, 0.5, 0.12, 0.75 * radial, R), 0.1)
        return d + 0.04 * noise(P)

    ext = np.array([1.45, 1.45, 0.85])
    return f, -ext, ext, [(2, False)]


def two_blobs(rng, gap, merge=False):
    n1, n2 = Noise(rng), Noise(rng)
    r1, r2 = rng.uniform(0.55, 0.75), rng.uniform(0.45, 0.7)
    amp = 0.05
    # blob 1 at the origin, blob 2 along +x; their nearest points are `gap` apart (gap < 0:
    # overlap), measured along x on the smoothed noise-free spheres; noise is faded out near
    # the contact so the gap is what we ask
    c2 = np.array([r1 + r2 + gap, 0.0, 0.0])
    xc = r1 + gap / 2

    def f(P):
        fade = np.clip(length(P - np.array([xc, 0, 0])) / 0.5, 0, 1) ** 2
        d1 = sd_sphere(P, (0, 0, 0), r1) + amp * fade * n1(P)
        d2 = sd_sphere(P, c2, r2) + amp * fade * n2(P)
        if merge:
            return smin(d1, d2, 0.15)
        return np.minimum(d1, d2)

    lo = np.array([-r1 - 0.25, -max(r1, r2) - 0.25, -max(r1, r2) - 0.25])
    hi = np.array([c2[0] + r2 + 0.25, max(r1, r2) + 0.25, max(r1, r2) + 0.25])
    shells = [(0, False)] if merge else [(0, False), (0, False)]
    return f, lo, hi, shells


def blobs_near(rng):
    return two_blobs(rng, rng.uniform(0.05, 0.08))


def blobs_near_wide(rng):
    return two_blobs(rng, rng.uniform(0.1, 0.14))


def blobs_merged(rng):
    return two_blobs(rng, rng.uniform(-0.08, -0.04), merge=True)


def blob_cavity(rng, ball_inside=False):
    outer, lo, hi, _ = star_blob(rng, amp=(0.1, 0.2), scale=(0.9, 1.3))
    rc = rng.uniform(0.35, 0.45)
    cc = rng.uniform(-0.1, 0.1, size=3)
    gap = rng.uniform(0.17, 0.22)  # between the inner ball and the cavity's wall

    def f(P):
        d = np.maximum(outer(P), -sd_sphere(P, cc, rc))
        if ball_inside:
            d = np.minimum(d, sd_sphere(P, cc, rc - gap))
        return d

    shells = [(0, False), (0, True)] + ([(0, False)] if ball_inside else [])
    return f, lo, hi, shells


def blob_with_cavity(rng):
    return blob_cavity(rng)


def ball_in_hollow_blob(rng):
    return blob_cavity(rng, ball_inside=True)


def random_tree(rng, depth, p0, d0, length0, r0):
    """Segments (a, b, ra, rb) of a random branching tree."""
    segs = []

    def grow(p, d, L, r, lvl):
        # a slightly curved branch in 3 pieces
        pts = [p]
        dd = d.copy()
        for _ in range(3):
            dd = dd + rng.normal(scale=0.25, size=3)
            dd /= np.linalg.norm(dd)
            pts.append(pts[-1] + dd * L / 3)
        for i in range(3):
            ra = r * (1 - 0.12 * i / 3)
            segs.append((pts[i], pts[i + 1], ra, r * (1 - 0.12 * (i + 1) / 3)))
        if lvl < depth:
            perp = np.cross(dd, rng.normal(size=3))
            perp /= np.linalg.norm(perp)
            for s in (-1, 1):
                ang = rng.uniform(0.45, 0.8)
                nd = np.cos(ang) * dd + s * np.sin(ang) * perp
                grow(pts[-1], nd / np.linalg.norm(nd), L * 0.72, r * 0.72, lvl + 1)

    grow(np.asarray(p0, float), np.asarray(d0, float), length0, r0, 0)
    return segs


def vessel_tree(rng, depth=3, loop=False):
    segs = random_tree(rng, depth, (0, 0, -1.0), (0, 0, 1.0), 0.9, 0.13)
    if loop:
        # an anastomosis: join the tips of two leaves of different main branches
        n = len(segs)
        leaves = [segs[i][1] for i in range(n) if not any(np.allclose(segs[i][1], s[0]) for s in segs)]
        a, b = leaves[0], leaves[-1]
        segs.append((a, b, 0.05, 0.05))
    pts = np.array([s[0] for s in segs] + [s[1] for s in segs])

    def f(P):
        d = None
        for a, b, ra, rb in segs:
            di = sd_tapered_capsule(P, a, b, ra, rb)
            d = di if d is None else smin(d, di, 0.04)
        return d

    lo = pts.min(axis=0) - 0.3
    hi = pts.max(axis=0) + 0.3
    return f, lo, hi, [(1 if loop else 0, False)]


def vessel_tree3(rng):
    return vessel_tree(rng, 3)


def vessel_tree4(rng):
    return vessel_tree(rng, 4)


def vessel_tree_loop(rng):
    return vessel_tree(rng, 3, loop=True)


def horseshoe(rng):
    Rmaj = rng.uniform(0.8, 1.0)
    rmin = rng.uniform(0.18, 0.3)
    gap = rng.uniform(0.5, 1.1)  # opening angle
    noise = Noise(rng)
    a0 = gap / 2
    n = 40
    angs = np.linspace(a0, 2 * np.pi - a0, n)
    pts = np.stack([Rmaj * np.cos(angs), Rmaj * np.sin(angs), 0.15 * np.sin(2 * angs)], axis=1)

    def f(P):
        return polyline_tube(P, pts, rmin) + 0.06 * rmin * noise(P)

    ext = np.array([Rmaj + rmin + 0.2, Rmaj + rmin + 0.2, rmin + 0.35])
    return f, -ext, ext, [(0, False)]


def bent_capsule(rng):
    # a thick C: a capsule along a parabola-like arc, fattening in the middle
    t = np.linspace(-1, 1, 30)
    bend = rng.uniform(0.7, 1.1)
    pts = np.stack([t * 1.1, bend * (1 - t * t) - 0.5, 0.2 * t**3], axis=1)
    noise = Noise(rng)

    def f(P):
        d = None
        for i in range(len(pts) - 1):
            r = 0.18 + 0.1 * (1 - abs(t[i]))
            di = sd_capsule(P, pts[i], pts[i + 1], r)
            d = di if d is None else np.minimum(d, di)
        return d + 0.03 * noise(P)

    lo = pts.min(axis=0) - 0.5
    hi = pts.max(axis=0) + 0.5
    return f, lo, hi, [(0, False)]


def bowl_sheet(rng):
    """A spherical cap shell: width ~2.2, thickness 0.2 (1/10), rounded rim."""
    Rs = rng.uniform(1.3, 1.8)
    th = 0.2
    half = rng.uniform(0.7, 0.85)  # cap half-angle ~ rim radius Rs*sin
    half = min(half, 1.1 / Rs)
    noise = Noise(rng)

    def f(P):
        Q = P + np.array([0, 0, Rs])
        r = length(Q)
        shell = np.abs(r - Rs) - th / 2
        # angle from +z
        ang = np.arccos(np.clip(Q[..., 2] / np.maximum(r, 1e-9), -1, 1))
        cut = (ang - half) * Rs
        return smax(shell, cut, 0.05) + 0.02 * noise(P)

    rim = Rs * np.sin(half) + 0.3
    lo = np.array([-rim, -rim, Rs * np.cos(half) - Rs - 0.3])
    hi = np.array([rim, rim, 0.3])
    return f, lo, hi, [(0, False)]


def saddle_sheet(rng):
    """A saddle-shaped slab, 0.2 thick, in a rounded square ~2.2 wide."""
    a = rng.uniform(0.25, 0.4)
    th = 0.2

    def f(P):
        x, y, z = P[..., 0], P[..., 1], P[..., 2]
        h = a * (x * x - y * y)
        sheet = np.abs(z - h) / np.sqrt(1 + (2 * a * x) ** 2 + (2 * a * y) ** 2) - th / 2
        rim = np.sqrt(x**4 + y**4) ** 0.5 - 1.1
        return smax(sheet, rim, 0.05)

    lo = np.array([-1.4, -1.4, -a * 1.3 - 0.4])
    hi = np.array([1.4, 1.4, a * 1.3 + 0.4])
    return f, lo, hi, [(0, False)]


def kidney(rng):
    noise = Noise(rng)
    bend = rng.uniform(0.6, 0.9)

    def f(P):
        x, y, z = P[..., 0], P[..., 1], P[..., 2]
        # bend the x axis into an arc: y' = y - bend*(x^2)/2 ... then an ellipsoid, minus a
        # dimple (the hilum) on the concave side
        Q = np.stack([x, y + bend * 0.5 * x * x, z], axis=-1)
        d = sd_ellipsoid(Q, (0, 0, 0), (1.0, 0.5, 0.42))
        hil = sd_ellipsoid(P, (0, 0.62, 0), (0.28, 0.25, 0.2))
        return smax(d, -hil, 0.1) + 0.02 * noise(P)

    ext = np.array([1.25, 1.0, 0.65])
    return f, -ext, ext, [(0, False)]


def lung(rng):
    """One lung: three ellipsoidal lobes smoothly joined (genus 0)."""
    noise = Noise(rng, wmin=2, wmax=5)
    lobes = [
        ((0.0, 0.0, 0.55), (0.55, 0.45, 0.55)),
        ((0.05, 0.05, -0.1), (0.65, 0.5, 0.5)),
        ((0.0, -0.05, -0.7), (0.8, 0.6, 0.45)),
    ]
    jit = rng.normal(scale=0.05, size=(3, 3))

    def f(P):
        d = None
        for (c, r), j in zip(lobes, jit):
            di = sd_ellipsoid(P, np.array(c) + j, r)
            d = di if d is None else smin(d, di, 0.12)
        return d + 0.03 * noise(P)

    ext = np.array([1.1, 0.9, 1.4])
    return f, -ext, ext, [(0, False)]


def lungs_bronchi(rng):
    """Two lungs joined by a trachea / bronchi tree (one shell, genus 0)."""
    noise = Noise(rng, wmin=2, wmax=5)
    jit = rng.normal(scale=0.04, size=(2, 3))

    def f(P):
        L = sd_ellipsoid(P, np.array((-0.75, 0, -0.2)) + jit[0], (0.5, 0.45, 0.9))
        R = sd_ellipsoid(P, np.array((0.75, 0, -0.25)) + jit[1], (0.55, 0.48, 0.95))
        tr = sd_capsule(P, (0, 0, 1.1), (0, 0, 0.35), 0.1)
        bl = sd_capsule(P, (0, 0, 0.35), (-0.6, 0, 0.0), 0.08)
        br = sd_capsule(P, (0, 0, 0.35), (0.6, 0, 0.0), 0.08)
        d = smin(smin(L, R, 0.0), smin(tr, smin(bl, br, 0.05), 0.05), 0.08)
        return d + 0.025 * noise(P)

    ext = np.array([1.5, 0.75, 1.4])
    return f, -ext, ext, [(0, False)]


def hollow_torus(rng):
    Rmaj = rng.uniform(0.8, 1.0)
    rmin = rng.uniform(0.33, 0.4)
    noise = Noise(rng)

    def f(P):
        outer = sd_torus(P, Rmaj, rmin) + 0.03 * noise(P)
        inner = sd_torus(P, Rmaj, rmin * 0.55)
        return np.maximum(outer, -inner)

    ext = np.array([Rmaj + rmin + 0.2, Rmaj + rmin + 0.2, rmin + 0.2])
    return f, -ext, ext, [(1, False), (1, True)]


def linked_tori(rng):
    Rmaj = rng.uniform(0.6, 0.7)
    rmin = rng.uniform(0.14, 0.18)
    n1, n2 = Noise(rng), Noise(rng)
    R2 = rot_matrix((1, 0, 0), np.pi / 2)

    def f(P):
        a = sd_torus(P, Rmaj, rmin) + 0.03 * n1(P)
        b = sd_torus(P, Rmaj, rmin, (Rmaj, 0, 0), R2) + 0.03 * n2(P)
        return np.minimum(a, b)

    lo = np.array([-Rmaj - rmin - 0.2, -Rmaj - rmin - 0.2, -Rmaj - rmin - 0.2])
    hi = np.array([2 * Rmaj + rmin + 0.2, Rmaj + rmin + 0.2, Rmaj + rmin + 0.2])
    return f, lo, hi, [(1, False), (1, False)]


def trefoil(rng):
    s = np.linspace(0, 2 * np.pi, 181)
    pts = np.stack([np.sin(s) + 2 * np.sin(2 * s), np.cos(s) - 2 * np.cos(2 * s), -np.sin(3 * s)], axis=1)
    pts *= 0.38
    r = rng.uniform(0.13, 0.17)

    def f(P):
        return polyline_tube(P, pts, r)

    lo = pts.min(axis=0) - r - 0.2
    hi = pts.max(axis=0) + r + 0.2
    return f, lo, hi, [(1, False)]


def mug(rng):
    f0, lo, hi, _ = star_blob(rng, amp=(0.1, 0.15), scale=(0.9, 1.1))
    Rt = rot_matrix((1, 0, 0), np.pi / 2)
    xoff = rng.uniform(0.95, 1.1)

    def f(P):
        return smin(f0(P), sd_torus(P, 0.55, 0.12, (xoff, 0, 0), Rt), 0.1)

    lo = np.minimum(lo, -0.8)
    hi = np.maximum(hi, [xoff + 0.8, 0.8, 0.8])
    return f, lo, hi, [(1, False)]


CASES = (
    [("metaballs_%d" % i, metaballs) for i in range(6)]
    + [("star_%d" % i, star_blob) for i in range(5)]
    + [("torus_%d" % i, noisy_torus) for i in range(4)]
    + [("genus2_row_%d" % i, genus2_row) for i in range(2)]
    + [("genus2_pretzel", pretzel_implicit), ("genus2_handles", sphere_two_handles)]
    + [("genus3_row", genus3_row), ("genus5_ring", genus5_ring)]
    + [("blobs_near_%d" % i, blobs_near) for i in range(2)]
    + [("blobs_near_wide", blobs_near_wide), ("blobs_merged", blobs_merged)]
    + [("cavity_%d" % i, blob_with_cavity) for i in range(2)]
    + [("ball_in_cavity_%d" % i, ball_in_hollow_blob) for i in range(2)]
    + [("vessel3_%d" % i, vessel_tree3) for i in range(2)]
    + [("vessel4_0", vessel_tree4), ("vessel_loop", vessel_tree_loop)]
    + [("horseshoe_%d" % i, horseshoe) for i in range(2)]
    + [("bent_capsule", bent_capsule)]
    + [("bowl_sheet_%d" % i, bowl_sheet) for i in range(2)]
    + [("saddle_sheet", saddle_sheet)]
    + [("kidney", kidney), ("lung", lung), ("lungs_bronchi", lungs_bronchi)]
    + [("hollow_torus", hollow_torus), ("linked_tori", linked_tori), ("trefoil", trefoil)]
    + [("mug", mug)]
)

# ----------------------------------------------------------------------------- meshing


def polygonise(f, lo, hi, res):
    lo = np.asarray(lo, float)
    hi = np.asarray(hi, float)
    h = (hi - lo).max() / res
    n = np.ceil((hi - lo) / h).astype(int) + 3
    origin = lo - h
    axes = [origin[i] + h * np.arange(n[i]) for i in range(3)]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    P = np.stack([X, Y, Z], axis=-1)
    vol = np.empty(n)
    for i in range(n[0]):  # slab by slab: less memory
        vol[i] = f(P[i])
    # a field value (nearly) 0 on a grid node puts several marching-cubes vertices on that
    # node (zero-area faces, coincident vertices); move such values off zero, outward
    small = 1e-3 * h
    vol[np.abs(vol) < small] = small
    if not (vol[0].min() > 0 and vol[-1].min() > 0 and vol[:, 0].min() > 0 and vol[:, -1].min() > 0
            and vol[:, :, 0].min() > 0 and vol[:, :, -1].min() > 0):
        raise ValueError("surface touches the grid boundary")
    verts, faces, _, _ = marching_cubes(vol, 0.0, spacing=(h, h, h), method="lewiner")
    verts = verts + origin
    return verts, faces.astype(np.int64), h


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def area(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def components(V, F):
    nv = len(V)
    r = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    c = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    g = coo_matrix((np.ones(len(r)), (r, c)), shape=(nv, nv))
    ncomp, lab = connected_components(g, directed=False)
    return ncomp, lab


def topology(V, F):
    """Per component: dict(genus, cavity, volume, faces, manifold); components sorted."""
    ncomp, lab = components(V, F)
    flab = lab[F[:, 0]]
    out = []
    for k in range(ncomp):
        Fk = F[flab == k]
        if len(Fk) == 0:
            continue
        vk = np.unique(Fk)
        e = np.sort(np.concatenate([Fk[:, [0, 1]], Fk[:, [1, 2]], Fk[:, [2, 0]]]), axis=1)
        ue, cnt = np.unique(e, axis=0, return_counts=True)
        # orientation: each directed edge once
        de = np.concatenate([Fk[:, [0, 1]], Fk[:, [1, 2]], Fk[:, [2, 0]]])
        ude = np.unique(de, axis=0)
        chi = len(vk) - len(ue) + len(Fk)
        vol = signed_volume(V, Fk)
        out.append(
            dict(
                genus=(2 - chi) // 2,
                chi=int(chi),
                cavity=bool(vol < 0),
                volume=float(vol),
                faces=int(len(Fk)),
                manifold=bool((cnt == 2).all() and len(ude) == len(de)),
            )
        )
    return out


def drop_small(V, F, frac=1e-3):
    """Remove components whose |volume| is below frac of the largest; returns V, F, dropped."""
    ncomp, lab = components(V, F)
    flab = lab[F[:, 0]]
    vols = np.array([abs(signed_volume(V, F[flab == k])) if (flab == k).any() else 0 for k in range(ncomp)])
    keep = vols >= frac * vols.max()
    dropped = int((~keep & (vols > 0)).sum())
    F2 = F[keep[flab]]
    used = np.unique(F2)
    remap = -np.ones(len(V), np.int64)
    remap[used] = np.arange(len(used))
    return V[used], remap[F2], dropped


def write_ply(path, V, F):
    with open(path, "wb") as fh:
        fh.write(
            (
                "ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                "property double x\nproperty double y\nproperty double z\n"
                "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                % (len(V), len(F))
            ).encode()
        )
        fh.write(np.ascontiguousarray(V, dtype="<f8").tobytes())
        rec = np.empty(len(F), dtype=[("n", "u1"), ("i", "<i4", (3,))])
        rec["n"] = 3
        rec["i"] = F
        fh.write(rec.tobytes())


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def shells_key(shells):
    return sorted([int(g), bool(c)] for g, c in shells)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/oprobe"
    mdir = os.path.join(out, "meshes")
    os.makedirs(mdir, exist_ok=True)
    manifest = []
    rejected = []
    check_refusals = []
    t00 = time.time()
    for idx, (name, builder) in enumerate(CASES):
        ok = None
        notes = []
        for attempt in range(MAX_TRIES):
            seed = 1000 * idx + attempt
            rng = np.random.default_rng(seed)
            t0 = time.time()
            try:
                f, lo, hi, expected = builder(rng)
                V, F, h = polygonise(f, lo, hi, RES)
            except ValueError as e:
                notes.append("seed %d: %s" % (seed, e))
                continue
            if signed_volume(V, F) < 0:
                F = F[:, ::-1].copy()
            V, F, dropped = drop_small(V, F)
            topo = topology(V, F)
            got = shells_key([(c["genus"], c["cavity"]) for c in topo])
            exp = shells_key(expected)
            man = all(c["manifold"] for c in topo)
            if got != exp or not man:
                notes.append("seed %d: got %s (manifold %s), want %s" % (seed, got, man, exp))
                continue
            R = random_rotation(rng)
            V = V @ R.T
            cand = dict(
                name=name,
                builder=builder.__name__,
                seed=seed,
                attempts=attempt + 1,
                expected=exp,
                components=topo,
                tiny_components_dropped=dropped,
                grid_cell=h,
                volume=float(signed_volume(V, F)),
                area=float(area(V, F)),
                vertices=int(len(V)),
                faces=int(len(F)),
                bbox=[V.min(axis=0).tolist(), V.max(axis=0).tolist()],
                rotation=R.tolist(),
                gen_seconds=time.time() - t0,
            )
            path = os.path.join(mdir, name + ".ply")
            write_ply(path, V, F)
            cand["path"] = path
            p = subprocess.run([DELONE, "check", path, "--json"], capture_output=True, text=True)
            try:
                cj = json.loads(p.stdout)
            except json.JSONDecodeError:
                cj = None
            if not (cj and cj.get("ok")):
                bad = {}
                if cj:
                    for k, v in cj.items():
                        if isinstance(v, list) and v and k != "components":
                            bad[k] = len(v)
                else:
                    bad = {"rc": p.returncode, "stderr": p.stderr.strip()[:200]}
                os.makedirs(os.path.join(out, "refused_meshes"), exist_ok=True)
                os.replace(path, os.path.join(out, "refused_meshes", "%s_seed%d.ply" % (name, seed)))
                check_refusals.append(dict(name=name, seed=seed, problems=bad))
                notes.append("seed %d: refused by delone check: %s" % (seed, bad))
                print("%-18s seed %5d REFUSED by delone check: %s" % (name, seed, bad), flush=True)
                continue
            ok = cand
            break
        if ok is None:
            rejected.append(dict(name=name, notes=notes))
            print("%-18s DROPPED: %s" % (name, notes[-1] if notes else "?"), flush=True)
            continue
        ok["notes"] = notes
        manifest.append(ok)
        print(
            "%-18s seed %5d try %d  %s  faces %6d  vol %.3f  cell %.4f  %.1fs"
            % (name, seed, ok["attempts"], exp, len(F), ok["volume"], h, ok["gen_seconds"]),
            flush=True,
        )
    with open(os.path.join(out, "manifest.json"), "w") as fh:
        json.dump(dict(cases=manifest, rejected=rejected, check_refusals=check_refusals, res=RES),
                  fh, indent=1)
    print("%d meshes kept, %d cases dropped; %d generated meshes refused by delone check, %.0f s"
          % (len(manifest), len(rejected), len(check_refusals), time.time() - t00))


if __name__ == "__main__":
    main()
