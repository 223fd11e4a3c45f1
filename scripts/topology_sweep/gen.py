#!/usr/bin/env python3
"""Generate SLC contour stacks with known expected topology.
Each case: levels = list of list of contours (local coords, unit 'size' s), expected
list of (genus, is_cavity) shells, optional expected volume."""
import math, random, json, os, sys

# Usage: gen.py DIR — writes DIR/cases/*.slc and DIR/manifest.json.
DIR = sys.argv[1] if len(sys.argv) > 1 else 'topology-sweep'
OUT = os.path.join(DIR, 'cases')

def square(cx, cy, s):
    h = s / 2
    return [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)]

def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]

def circle(cx, cy, r, n=32, a0=0.0):
    return [(cx + r * math.cos(a0 + 2 * math.pi * i / n), cy + r * math.sin(a0 + 2 * math.pi * i / n)) for i in range(n)]

def lshape(cx, cy, s):
    h = s / 2
    pts = [(0, 0), (s, 0), (s, h), (h, h), (h, s), (0, s)]
    return [(cx - h + x, cy - h + y) for x, y in pts]

def star(cx, cy, R, r, tips):
    pts = []
    for i in range(2 * tips):
        rad = R if i % 2 == 0 else r
        a = math.pi * i / tips + math.pi / 2
        pts.append((cx + rad * math.cos(a), cy + rad * math.sin(a)))
    return pts

def area(p):
    a = 0
    for i in range(len(p)):
        x0, y0 = p[i]; x1, y1 = p[(i + 1) % len(p)]
        a += x0 * y1 - x1 * y0
    return a / 2

def hull_keep_collinear(pts):
    pts = sorted(set((round(x, 12), round(y, 12)) for x, y in pts))
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    eps = 1e-12
    lower = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) < -eps:
            lower.pop()
        lower.append(p)
    upper = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) < -eps:
            upper.pop()
        upper.append(p)
    h = lower[:-1] + upper[:-1]
    # remove duplicates preserving order
    out = []
    for p in h:
        if not out or p != out[-1]:
            out.append(p)
    if out[0] == out[-1]:
        out.pop()
    return out

def hull_strict(pts):
    h = hull_keep_collinear(pts)
    # drop collinear
    out = []
    n = len(h)
    for i in range(n):
        a, b, c = h[i - 1], h[i], h[(i + 1) % n]
        cr = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if abs(cr) > 1e-12:
            out.append(b)
    return out

def bbox(cs, m):
    xs = [x for c in cs for x, _ in c]; ys = [y for c in cs for _, y in c]
    return rect(min(xs) - m, min(ys) - m, max(xs) + m, max(ys) + m)

def shape(kind, cx, cy, s):
    if kind == 'sq': return square(cx, cy, s)
    if kind == 'ci': return circle(cx, cy, s / 2, 32)
    if kind == 'L': return lshape(cx, cy, s)
    raise ValueError(kind)

def row(kind, k, s, gap, layout='row'):
    cs = []
    if layout == 'row':
        for i in range(k):
            cs.append(shape(kind, i * (s + gap), 0, s))
    else:  # grid 2x2
        for i in range(k):
            cs.append(shape(kind, (i % 2) * (s + gap), (i // 2) * (s + gap), s))
    return cs

def cover(cs, mode, s):
    allp = [p for c in cs for p in c]
    if mode == 'tight': return hull_keep_collinear(allp)
    if mode == 'tightstrict': return hull_strict(allp)
    if mode == 'loose': return bbox(cs, 0.3 * s)
    raise ValueError(mode)

def annulus(cx, cy, R, r, hx=0.0, hy=0.0, n=32, hn=None):
    return [circle(cx, cy, R, n), circle(cx + hx, cy + hy, r, hn or n)[::-1]]

CASES = []

def add(name, levels, shells, volume=None):
    CASES.append(dict(name=name, levels=levels, shells=shells, volume=volume))

S = 1.0
# 1. Branching
for kind in ['sq', 'ci', 'L']:
    for k in [2, 3, 4]:
        for layout in (['row', 'grid'] if k == 4 else ['row']):
            for gapf in [0.1, 2.0]:
                for cm in ['tight', 'tightstrict', 'loose']:
                    cs = row(kind, k, S, gapf * S, layout)
                    cv = cover(cs, cm, S)
                    for pat in ['k1', 'kk1', 'k11', 'kkk11', '1k', '1kk']:
                        lv = [cs if ch == 'k' else [cv] for ch in pat]
                        add(f'br_{kind}{k}{layout}_g{gapf}_{cm}_{pat}', lv, [(0, False)])
# 2. Y shapes
for kind in ['sq', 'ci', 'L']:
    for gapf in [0.1, 0.5, 2.0]:
        for cm in ['tight', 'loose']:
            c2 = row(kind, 2, S, gapf * S); o2 = cover(c2, cm, S)
            c3 = row(kind, 3, S, gapf * S); o3 = cover(c3, cm, S)
            add(f'y_{kind}_g{gapf}_{cm}_1221', [[o2], c2, c2, [o2]], [(1, False)])
            add(f'y_{kind}_g{gapf}_{cm}_121', [[o2], c2, [o2]], [(1, False)])
            add(f'y_{kind}_g{gapf}_{cm}_12221', [[o2], c2, c2, c2, [o2]], [(1, False)])
            add(f'y_{kind}_g{gapf}_{cm}_11211', [[o2], [o2], c2, [o2], [o2]], [(1, False)])
            add(f'y_{kind}_g{gapf}_{cm}_212', [c2, [o2], c2], [(0, False)])
            add(f'y_{kind}_g{gapf}_{cm}_22122', [c2, c2, [o2], c2, c2], [(0, False)])
            add(f'y_{kind}_g{gapf}_{cm}_131', [[o3], c3, [o3]], [(2, False)])
            add(f'y_{kind}_g{gapf}_{cm}_1331', [[o3], c3, c3, [o3]], [(2, False)])
# 3. Holes
for n in [32, 8]:
    for rr in [0.3, 0.7]:
        D = [circle(0, 0, 2 * S, n)]
        A = annulus(0, 0, 2 * S, rr * 2 * S, n=n)
        add(f'ho_n{n}_r{rr}_bubble3', [D, A, D], [(0, False), (0, True)])
        add(f'ho_n{n}_r{rr}_bubble4', [D, A, A, D], [(0, False), (0, True)])
        add(f'ho_n{n}_r{rr}_bubble5', [D, A, A, A, D], [(0, False), (0, True)])
        add(f'ho_n{n}_r{rr}_tube2', [A, A], [(1, False)])
        add(f'ho_n{n}_r{rr}_tube3', [A, A, A], [(1, False)])
        add(f'ho_n{n}_r{rr}_tube5', [A] * 5, [(1, False)])
        add(f'ho_n{n}_r{rr}_blind', [D, A, A], [(0, False)])
        add(f'ho_n{n}_r{rr}_blind2', [D, A], [(0, False)])
    # shifting hole, overlapping
    r = 0.5 * S
    for sh in [0.3, 0.6]:
        lv = [annulus(0, 0, 2 * S, r, hx=(i % 2) * sh * S * 1.0, n=n) for i in range(5)]
        add(f'ho_n{n}_shift{sh}_tube2', lv[:2], [(1, False)])
        add(f'ho_n{n}_shift{sh}_tube3', lv[:3], [(1, False)])
        add(f'ho_n{n}_shift{sh}_tube5', lv, [(1, False)])
        lvd = [[circle(0, 0, 2 * S, n)]] + lv[1:4] + [[circle(0, 0, 2 * S, n)]]
        add(f'ho_n{n}_shift{sh}_bubble5', lvd, [(0, False), (0, True)])
        add(f'ho_n{n}_shift{sh}_bubble4', lvd[:3] + [lvd[4]], [(0, False), (0, True)])
    # non-overlapping shift: holes at x=-1 and x=+1 radius 0.4
    HA = annulus(0, 0, 2 * S, 0.4 * S, hx=-1.0 * S, n=n)
    HB = annulus(0, 0, 2 * S, 0.4 * S, hx=1.0 * S, n=n)
    D = [circle(0, 0, 2 * S, n)]
    add(f'ho_n{n}_jump_AB', [HA, HB], [(0, False)])  # two blind dents
    add(f'ho_n{n}_jump_AABB', [HA, HA, HB, HB], [(0, False)])
    add(f'ho_n{n}_jump_ABA', [HA, HB, HA], [(0, False), (0, True)])  # middle hole is a bubble
    add(f'ho_n{n}_jump_DABD', [D, HA, HB, D], [(0, False), (0, True), (0, True)])
    add(f'ho_n{n}_jump_DAABBD', [D, HA, HA, HB, HB, D], [(0, False), (0, True), (0, True)])
# 4. Two objects side by side merging
for kind in ['sq', 'ci']:
    for gapf in [0.1, 2.0]:
        for cm in ['tight', 'loose']:
            c2 = row(kind, 2, S, gapf * S); o2 = cover(c2, cm, S)
            add(f'mg_{kind}_g{gapf}_{cm}_221', [c2, c2, [o2]], [(0, False)])
            add(f'mg_{kind}_g{gapf}_{cm}_22221', [c2, c2, c2, c2, [o2]], [(0, False)])
            add(f'mg_{kind}_g{gapf}_{cm}_21', [c2, [o2]], [(0, False)])
            add(f'mg_{kind}_g{gapf}_{cm}_2212', [c2, c2, [o2], c2], [(0, False)])
            add(f'mg_{kind}_g{gapf}_{cm}_22122', [c2, c2, [o2], c2, c2], [(0, False)])
            add(f'mg_{kind}_g{gapf}_{cm}_2222', [c2, c2, c2, c2], [(0, False), (0, False)])
# 5. Prisms
prs = {'sq': square(0, 0, S), 'sqrot': [(0.5, 0), (0, 0.5), (-0.5, 0), (0, -0.5)],
       'c64': circle(0, 0, S, 64), 'star10': star(0, 0, S, 0.4 * S, 10), 'star5': star(0, 0, S, 0.4 * S, 5),
       'L': lshape(0, 0, S), 'comb': [(0, 0), (5, 0), (5, 1), (4, 1), (4, 0.2), (3, 0.2), (3, 1), (2, 1), (2, 0.2), (1, 0.2), (1, 1), (0, 1)]}
for nm, p in prs.items():
    for nl in [2, 3, 5]:
        add(f'pr_{nm}_{nl}', [[p]] * nl, [(0, False)], volume=('prism', abs(area(p)), nl - 1))
# 6. Size ratio and tiny
for ratio in [10, 100]:
    big = circle(0, 0, S, 32); small = circle(0, 0, S / ratio, 32)
    small_off = circle(0.8 * S, 0, S / ratio, 32)
    bsq = square(0, 0, 2 * S); ssq = square(0, 0, 2 * S / ratio)
    for nm, a, b in [('ci', big, small), ('cioff', big, small_off), ('sq', bsq, ssq), ('sq16', bsq, circle(0, 0, S / ratio, 16))]:
        add(f'ra{ratio}_{nm}_bs', [[a], [b]], [(0, False)])
        add(f'ra{ratio}_{nm}_bsb', [[a], [b], [a]], [(0, False)])
        add(f'ra{ratio}_{nm}_sbs', [[b], [a], [b]], [(0, False)])
        add(f'ra{ratio}_{nm}_bbsb', [[a], [a], [b], [a]], [(0, False)])
for tf in [1e-3, math.sqrt(1e-3)]:  # linear factor 1e-3, or area factor 1e-3
    n = square(0, 0, S); t = square(0.5 * S + 0.2 * S, 0, tf * S)
    tin = square(0.3 * S, 0, tf * S)
    add(f'ti{tf:.3g}_side_cap', [[n, t], [n]], [(0, False), (0, False)])
    add(f'ti{tf:.3g}_side_prism', [[n, t], [n, t]], [(0, False), (0, False)])
    add(f'ti{tf:.3g}_side_prism3', [[n, t], [n, t], [n, t]], [(0, False), (0, False)])
    add(f'ti{tf:.3g}_side_mid', [[n], [n, t], [n]], [(0, False), (0, False)])
    cvr = bbox([n, t], 0.1 * S)
    add(f'ti{tf:.3g}_side_cover', [[n, t], [cvr]], [(0, False)])
    add(f'ti{tf:.3g}_above', [[n], [tin]], [(0, False)])
    add(f'ti{tf:.3g}_above3', [[n], [tin], [n]], [(0, False)])
    # tiny hole
    add(f'ti{tf:.3g}_hole_tube', [[n, tin[::-1]], [n, tin[::-1]]], [(1, False)])


def transform_factory(rot, size, seed, jit):
    rng = random.Random(seed)
    th = (math.sqrt(2) - 1) * 1.7 if rot else 0.0
    c, s_ = math.cos(th), math.sin(th)
    off = (math.pi * size, math.e * size) if rot else (0.0, 0.0)
    cache = {}
    def T(p):
        key = (round(p[0], 9), round(p[1], 9))
        if jit == 'consistent' and key in cache:
            return cache[key]
        x, y = p[0] * size, p[1] * size
        if rot:
            x, y = c * x - s_ * y + off[0], s_ * x + c * y + off[1]
            if jit != 'none':
                x += rng.uniform(-1, 1) * 1e-4 * size
                y += rng.uniform(-1, 1) * 1e-4 * size
        cache[key] = (x, y)
        return (x, y)
    return T

def write_slc(path, levels, T, dz, z0):
    with open(path, 'w') as f:
        f.write('SLC 0\n')
        f.write(f'S {len(levels)}\n')
        for i, lv in enumerate(levels):
            tot = sum(len(c) for c in lv)
            f.write(f'v {tot} z {z0 + i * dz!r}\n')
            for c in lv:
                f.write('{\n')
                for p in c:
                    x, y = T(p)
                    f.write(f'{x!r} {y!r}\n')
                f.write('}\n')

def main():
    variants = [
        # (tag, rot, size, dzfactor, jitter)
        ('a1', False, 1.0, 1.0, 'none'),
        ('a100', False, 100.0, 0.3, 'none'),
        ('r1c', True, 1.0, 1.0, 'consistent'),
        ('r1i', True, 1.0, 0.2, 'indep'),
        ('r1000c', True, 1000.0, 3.0, 'consistent'),
        ('r001i', True, 0.01, 1.0, 'indep'),
    ]
    os.makedirs(OUT, exist_ok=True)
    man = []
    for ci, case in enumerate(CASES):
        for vi, (tag, rot, size, dzf, jit) in enumerate(variants):
            T = transform_factory(rot, size, ci * 100 + vi, jit)
            dz = dzf * size
            z0 = (math.sqrt(3) * size) if rot else 0.0
            name = f"{case['name']}__{tag}"
            path = os.path.join(OUT, name + '.slc')
            write_slc(path, case['levels'], T, dz, z0)
            vol = None
            if case['volume']:
                _, a, nh = case['volume']
                vol = a * size * size * nh * dz
            man.append(dict(name=name, path=path, shells=case['shells'], volume=vol, jit=jit))
    json.dump(man, open(os.path.join(DIR, 'manifest.json'), 'w'), indent=0)
    print(len(CASES), 'cases', len(man), 'files')

if __name__ == '__main__':
    main()
