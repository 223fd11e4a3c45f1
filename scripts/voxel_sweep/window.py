#!/usr/bin/env python3
"""Cut a failing case down to two adjacent levels that still fail.

Usage: window.py RESULTS.json OUTDIR [NAME-FILTER]
For every failing case (topology or refusal) of a run.py result, every pair of adjacent
levels is written as its own SLC file and reconstructed; its expected topology is that of
the union of the two levels' regions in the plane (the solid between two levels, each
region joined to the regions it overlaps, is homotopy equivalent to that union: one shell
a connected component, genus = its holes), measured on a raster of a quarter pixel.  A
window is kept when delone's shells differ from that (or it panics, is refused, or its mesh
fails the check).  Writes OUTDIR/windows.json and the windows' files; needs numpy.
"""
import json, os, subprocess, sys
from collections import deque
import numpy as np

BIN = os.environ.get('DELONE_BIN', '/tmp/s19/delone_cur')

def read_slc(p):
    L = []; cur = None; c = None
    for line in open(p):
        t = line.split()
        if not t or t[0] in ('SLC', 'S', '}'):
            continue
        if t[0] == 'v':
            cur = (float(t[3]), []); L.append(cur)
        elif t[0] == '{':
            c = []; cur[1].append(c)
        else:
            c.append((float(t[0]), float(t[1])))
    return L

def write_slc(path, levels):
    with open(path, 'w') as fh:
        fh.write('SLC 0\nS %d\n' % len(levels))
        for z, loops in levels:
            fh.write('v %d z %r\n' % (sum(len(l) for l in loops), z))
            for lp in loops:
                fh.write('{\n' + ''.join('%r %r\n' % p for p in lp) + '}\n')

def raster(cs, X, Y):
    """even-odd fill of the contours on the sample grid X (columns), Y (rows)."""
    M = np.zeros((len(Y), len(X)), bool)
    for c in cs:
        P = np.array(c); Q = np.roll(P, -1, axis=0)
        for (x0, y0), (x1, y1) in zip(P, Q):
            if y0 == y1:
                continue
            lo, hi = min(y0, y1), max(y0, y1)
            rows = np.nonzero((Y >= lo) & (Y < hi))[0]
            if len(rows) == 0:
                continue
            xc = x0 + (Y[rows] - y0) * (x1 - x0) / (y1 - y0)
            for r, xx in zip(rows, xc):
                M[r, X > xx] ^= True
    return M

def label(M, conn8):
    lab = np.zeros(M.shape, int); n = 0
    H, W = M.shape
    nb = [(1, 0), (-1, 0), (0, 1), (0, -1)] + ([(1, 1), (1, -1), (-1, 1), (-1, -1)] if conn8 else [])
    for i, j in zip(*np.nonzero(M)):
        if lab[i, j]:
            continue
        n += 1; lab[i, j] = n; q = deque([(i, j)])
        while q:
            a, b = q.popleft()
            for da, db in nb:
                u, v = a + da, b + db
                if 0 <= u < H and 0 <= v < W and M[u, v] and not lab[u, v]:
                    lab[u, v] = n; q.append((u, v))
    return lab, n

def union_topology(l0, l1, step):
    pts = [p for _, cs in (l0, l1) for c in cs for p in c]
    xs = [p[0] for p in pts]; ys = [p[1] for p in pts]
    X = np.arange(min(xs) - 2 * step, max(xs) + 2 * step, step) + step * 0.0137
    Y = np.arange(min(ys) - 2 * step, max(ys) + 2 * step, step) + step * 0.0291
    U = raster(l0[1], X, Y) | raster(l1[1], X, Y)
    fl, nf = label(U, False)             # foreground 4-connected, background 8-connected
    bl, nb = label(~U, True)
    border = set(bl[0, :]) | set(bl[-1, :]) | set(bl[:, 0]) | set(bl[:, -1])
    genus = [0] * (nf + 1)
    for k in range(1, nb + 1):
        if k in border:
            continue
        i, j = np.argwhere(bl == k)[0]
        # the foreground component around this hole: walk left to the first foreground cell
        while j > 0 and not U[i, j]:
            j -= 1
        genus[fl[i, j]] += 1
    return sorted(genus[1:])

def main():
    res = json.load(open(sys.argv[1]))['results']
    outd = sys.argv[2]; filt = sys.argv[3] if len(sys.argv) > 3 else ''
    os.makedirs(outd, exist_ok=True)
    man = {}
    out = []
    for r in res:
        if not r['fails'] or filt not in r['name']:
            continue
        L = read_slc(r['path'])
        step = 60.0 / r['px_across'] / 4
        found = []
        for k in range(len(L) - 1):
            w = [L[k], L[k + 1]]
            name = f"{r['name']}_L{k}-{k + 1}"
            path = os.path.join(outd, name + '.slc'); ply = os.path.join(outd, name + '.ply')
            st = os.path.join(outd, name + '.json')
            write_slc(path, w)
            p = subprocess.run(['timeout', '120', BIN, 'reconstruct', path, '-q', '-o', ply, '--stats', st],
                               capture_output=True, text=True)
            exp = union_topology(L[k], L[k + 1], step)
            got = None; why = None
            if 'panicked' in p.stderr:
                why = 'panic'
            elif p.returncode != 0:
                why = 'refused'
            else:
                s = json.load(open(st))
                got = sorted(sh['genus'] for sh in s['shells'])
                c = subprocess.run([BIN, 'check', ply], capture_output=True, text=True)
                if c.returncode != 0:
                    why = 'check'
                elif got != exp:
                    why = 'topology'
            if why:
                found.append(dict(window=name, path=path, levels=[k, k + 1], why=why, exp_genera=exp,
                                  got_genera=got, points=sum(len(c) for _, cs in w for c in cs),
                                  err1=(p.stderr.strip().splitlines() or [''])[0][:300]))
            else:
                for f in (path, ply, st):
                    if os.path.exists(f):
                        os.remove(f)
        out.append(dict(name=r['name'], fails=r['fails'], windows=found))
        print(r['name'], r['fails'], r['got'], '->', [(f['levels'], f['why'], f['exp_genera'], f['got_genera'], f['points']) for f in found], flush=True)
    json.dump(out, open(os.path.join(outd, 'windows.json'), 'w'), indent=1)

if __name__ == '__main__':
    main()
