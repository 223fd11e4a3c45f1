"""Shared helpers of the organic probe: PLY reading, SLC levels, surface sampling, exact
point-to-mesh distance, clipped volume, and running `delone reconstruct` with a verdict."""
import json
import os
import re
import subprocess
import time

import numpy as np
from scipy.spatial import cKDTree

DELONE = os.environ.get("DELONE_BIN", "/tmp/oprobe/delone")
TIMEOUT = float(os.environ.get("TIMEOUT", "120"))
AXES = {"x": 0, "y": 1, "z": 2}


# ----------------------------------------------------------------------------- files


def read_ply(path):
    """Binary little-endian or ASCII PLY with a vertex element (x y z first, float/double)
    and a triangle face element (uchar count, int indices), as gen.py and delone write."""
    with open(path, "rb") as fh:
        data = fh.read()
    end = data.index(b"\n", data.index(b"end_header")) + 1
    header = data[:end].decode("ascii", "replace").splitlines()
    fmt = next(l.split()[1] for l in header if l.startswith("format"))
    elems = []
    for l in header:
        t = l.split()
        if not t:
            continue
        if t[0] == "element":
            elems.append([t[1], int(t[2]), []])
        elif t[0] == "property":
            elems[-1][2].append(t[1:])
    tmap = {"double": "f8", "float64": "f8", "float": "f4", "float32": "f4", "int": "i4",
            "int32": "i4", "uint": "u4", "uint32": "u4", "uchar": "u1", "uint8": "u1",
            "char": "i1", "short": "i2", "ushort": "u2"}
    if fmt == "ascii":
        toks = data[end:].split()
        pos = 0
        V = F = None
        for name, n, props in elems:
            if name == "vertex":
                k = len(props)
                arr = np.array(toks[pos : pos + n * k], dtype=float).reshape(n, k)
                pos += n * k
                V = arr[:, :3]
            elif name == "face":
                F = np.empty((n, 3), np.int64)
                for i in range(n):
                    c = int(toks[pos])
                    assert c == 3, "non-triangle face"
                    F[i] = [int(x) for x in toks[pos + 1 : pos + 4]]
                    pos += 1 + c
        return V, F
    assert fmt == "binary_little_endian", fmt
    pos = end
    V = F = None
    for name, n, props in elems:
        if name == "vertex":
            dt = np.dtype([(p[-1], "<" + tmap[p[0]]) for p in props])
            arr = np.frombuffer(data, dtype=dt, count=n, offset=pos)
            pos += n * dt.itemsize
            V = np.stack([arr["x"], arr["y"], arr["z"]], axis=1).astype(float)
        elif name == "face":
            p = props[0]
            assert p[0] == "list"
            dt = np.dtype([("n", "<" + tmap[p[1]]), ("i", "<" + tmap[p[2]], (3,))])
            arr = np.frombuffer(data, dtype=dt, count=n, offset=pos)
            assert (arr["n"] == 3).all(), "non-triangle face"
            pos += n * dt.itemsize
            F = arr["i"].astype(np.int64)
    return V, F


LEVEL_RE = re.compile(r"^v\s+(\d+)\s*$|^v\s+(\d+)\s+z\s+(\S+)\s*$", re.I)


def split_slc(text):
    """(header_mode, [level_text, ...]): the levels of an SLC file as written by `delone
    slice` (one `v` line per level, then its `o`/`n` lines or `z`, then `{ ... }` blocks)."""
    lines = text.splitlines()
    mode = "0"
    i = 0
    if lines[0].upper().startswith("SLC"):
        mode = lines[0].split()[1]
        i = 1
    assert lines[i].split()[0].upper() == "S"
    i += 1
    levels = []
    cur = None
    for l in lines[i:]:
        if l.startswith("v ") or l.startswith("V "):
            if cur is not None:
                levels.append("\n".join(cur))
            cur = [l]
        else:
            cur.append(l)
    if cur is not None:
        levels.append("\n".join(cur))
    return mode, levels


def join_slc(mode, levels):
    return "SLC %s\nS %d\n%s\n" % (mode, len(levels), "\n".join(levels))


def level_heights(path, axis):
    """Plane positions along `axis` of the levels of an SLC file written by `delone slice`."""
    mode, levels = split_slc(open(path).read())
    out = []
    for lv in levels:
        ls = lv.splitlines()
        if mode == "0":
            out.append(float(ls[0].split()[3]))
        else:
            o = next(l for l in ls if l.split()[0].lower() == "o")
            out.append(float(o.split()[1 + AXES[axis]]))
    return np.array(out)


# ----------------------------------------------------------------------------- geometry


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0


def sample_surface(V, F, n, rng, return_faces=False):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    ar = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    idx = rng.choice(len(F), size=n, p=ar / ar.sum())
    u = rng.random(n)
    v = rng.random(n)
    m = u + v > 1
    u[m], v[m] = 1 - u[m], 1 - v[m]
    P = a[idx] + u[:, None] * (b[idx] - a[idx]) + v[:, None] * (c[idx] - a[idx])
    return (P, idx) if return_faces else P


def point_triangle_distance(p, a, b, c):
    """Exact distances from points p[i] to triangles (a[i], b[i], c[i]) (Ericson, RTCD 5.1.5)."""
    ab = b - a
    ac = c - a
    ap = p - a
    d1 = np.einsum("ij,ij->i", ab, ap)
    d2 = np.einsum("ij,ij->i", ac, ap)
    bp = p - b
    d3 = np.einsum("ij,ij->i", ab, bp)
    d4 = np.einsum("ij,ij->i", ac, bp)
    cp = p - c
    d5 = np.einsum("ij,ij->i", ab, cp)
    d6 = np.einsum("ij,ij->i", ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = va + vb + vc
        v = vb / denom
        w = vc / denom
        q = a + v[:, None] * ab + w[:, None] * ac  # interior
        # edges
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    q[m] = a[m] + t_ab[m, None] * ab[m]
    m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    q[m] = a[m] + t_ac[m, None] * ac[m]
    m = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
    q[m] = b[m] + t_bc[m, None] * (c[m] - b[m])
    m = (d1 <= 0) & (d2 <= 0)
    q[m] = a[m]
    m = (d3 >= 0) & (d4 <= d3)
    q[m] = b[m]
    m = (d6 >= 0) & (d5 <= d6)
    q[m] = c[m]
    return np.linalg.norm(p - q, axis=1)


class Target:
    """A mesh to measure distances to. For each query point: an upper bound from a KD-tree
    of the mesh's vertices and surface samples, refined by the exact point-to-triangle
    distance to candidate triangles (those of the K nearest samples/vertices and the K
    nearest triangle centroids). The result is never above the true distance's upper bound
    and equals the true distance unless the nearest triangle is among none of the
    candidates (then it is within the sample spacing of it)."""

    K = 8

    def __init__(self, V, F, n_samples, rng):
        self.V, self.F = V, F
        S, sf = sample_surface(V, F, n_samples, rng, return_faces=True)
        vf = np.zeros(len(V), np.int64)
        vf[F[:, 0]] = np.arange(len(F))
        vf[F[:, 1]] = np.arange(len(F))
        vf[F[:, 2]] = np.arange(len(F))
        self.pts = np.vstack([V, S])
        self.pt_face = np.concatenate([vf, sf])
        self.tree = cKDTree(self.pts)
        self.ctree = cKDTree(V[F].mean(axis=1))
        self.A, self.B, self.Cc = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]

    def distances(self, Q, chunk=20000):
        out = np.empty(len(Q))
        for s in range(0, len(Q), chunk):
            q = Q[s : s + chunk]
            d0, i0 = self.tree.query(q, k=self.K)
            _, i1 = self.ctree.query(q, k=min(self.K, len(self.F)))
            cand = np.concatenate([self.pt_face[i0], i1.reshape(len(q), -1)], axis=1)
            m = cand.shape[1]
            qq = np.repeat(q, m, axis=0)
            c = cand.ravel()
            d = point_triangle_distance(qq, self.A[c], self.B[c], self.Cc[c]).reshape(len(q), m)
            out[s : s + chunk] = np.minimum(d.min(axis=1), d0[:, 0])
        return out

    def hausdorff_from(self, Q):
        """(max, mean) distance from the points Q to this surface."""
        if len(Q) == 0:
            return None, None
        d = self.distances(Q)
        return float(d.max()), float(d.mean())


def clipped_volume(V, F, axis, lo, hi):
    """Volume of the solid bounded by the closed mesh (V, F), clipped to lo <= x_axis <= hi,
    exactly: the divergence theorem with the field e_c x_c (c another axis), which has no
    flux through the cut planes, over the part of the surface between the planes."""
    c = (axis + 1) % 3
    T = V[F]  # (n, 3, 3)
    h = T[:, :, axis]
    inside = (h.min(axis=1) >= lo) & (h.max(axis=1) <= hi)
    outside = (h.max(axis=1) <= lo) | (h.min(axis=1) >= hi)

    def flux(tris):
        cr = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        return float(np.sum(cr[:, c] / 2 * tris[:, :, c].mean(axis=1)))

    total = flux(T[inside])
    for tri in T[~inside & ~outside]:
        poly = list(tri)
        for plane, keep_above in ((lo, True), (hi, False)):
            new = []
            for i in range(len(poly)):
                p, q = poly[i], poly[(i + 1) % len(poly)]
                sp = (p[axis] - plane) if keep_above else (plane - p[axis])
                sq = (q[axis] - plane) if keep_above else (plane - q[axis])
                if sp >= 0:
                    new.append(p)
                if (sp >= 0) != (sq >= 0):
                    t = sp / (sp - sq)
                    new.append(p + t * (q - p))
            poly = new
            if len(poly) < 3:
                break
        if len(poly) >= 3:
            fan = np.array([[poly[0], poly[i], poly[i + 1]] for i in range(1, len(poly) - 1)])
            total += flux(fan)
    return total


# ----------------------------------------------------------------------------- delone


def shells_key_from_stats(stats):
    return sorted([int(s["genus"]), bool(s["volume"] < 0)] for s in stats.get("shells", []))


def run_reconstruct(slc, out_ply, stats_path, method="psm", timeout=TIMEOUT):
    """Runs `delone reconstruct` and `delone check`; returns a dict with outcome
    (panic / timeout / refused / check_fail / ok_written) and details."""
    for p in (out_ply, stats_path):
        if os.path.exists(p):
            os.remove(p)
    t0 = time.time()
    cmd = [DELONE, "reconstruct", slc, "-q", "-o", out_ply, "--stats", stats_path, "--method", method]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired as e:
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        return dict(outcome="timeout", rc=None, stderr=err, wall=time.time() - t0)
    r = dict(rc=rc, stderr=err, wall=time.time() - t0)
    if rc == 101 or "panicked" in err:
        r["outcome"] = "panic"
        return r
    if rc != 0:
        r["outcome"] = "refused"
        return r
    try:
        r["stats"] = json.load(open(stats_path))
    except Exception as e:  # noqa: BLE001
        r["stats"] = None
        r["stats_error"] = str(e)
    c = subprocess.run([DELONE, "check", out_ply, "--json"], capture_output=True, text=True)
    try:
        cj = json.loads(c.stdout)
    except json.JSONDecodeError:
        cj = None
    r["check_rc"] = c.returncode
    r["check_ok"] = bool(cj and cj.get("ok") and c.returncode == 0)
    if cj:
        r["check_components"] = [
            dict(genus=k.get("genus"), signed_volume=k.get("signed_volume")) for k in cj.get("components", [])
        ]
        r["check_problems"] = {k: len(v) for k, v in cj.items() if isinstance(v, list) and v and k != "components"}
    r["outcome"] = "ok_written" if r["check_ok"] else "check_fail"
    return r


def first_line(s):
    for l in (s or "").splitlines():
        if l.strip():
            return l.strip()
    return ""


def error_line(s):
    """The first line that starts with "delone: error", or None."""
    return next((l.strip() for l in (s or "").splitlines() if l.startswith("delone: error")), None)
