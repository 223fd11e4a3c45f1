"""The synthetic PSM benchmark stacks of benches/README.md, written as SLC 0.

Usage: python3 benches/psm_stack.py KIND L N out.slc
then   /usr/bin/time ./target/release/delone reconstruct out.slc -q -o out.ply --stats s.json

L levels at z = -1 + 2 (k + 1/2) / L, N points per level at angles phi = k g + 2 pi i / N
(golden-angle phase g per level), on the contour of KIND:
  wobbly  r = sqrt(1 - z^2) (1 + 0.1 cos(5 phi + 3 z))            (the shape of benches/psm.rs)
  torso   r = sqrt(1 - z^2) (1 + 0.1 cos(5 phi + 3 z) + 0.05 cos(11 phi - 2 z)), x stretched by 1.8
  noisy   the torso with r moved by a uniform random amount in [-h/4, h/4), h = 2 pi sqrt(1 - z^2) / N
          (about a quarter of the point spacing; Python's random.Random(7), one stream for the
          whole stack): a scan-like contour, not smooth at the scale of its points
"""
import math
import random
import sys

kind, L, N, path = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
if kind not in ("wobbly", "torso", "noisy"):
    sys.exit(f"unknown kind {kind!r} (wobbly, torso or noisy)")
rng = random.Random(7)
g = 2.399963229728653
with open(path, "w") as f:
    f.write(f"SLC 0\nS {L}\n")
    for k in range(L):
        z = -1.0 + 2.0 * (k + 0.5) / L
        r = math.sqrt(1 - z * z)
        f.write(f"v {N} z {z!r}\n{{\n")
        for i in range(N):
            a = k * g + 2 * math.pi * i / N
            if kind == "wobbly":
                s = r * (1 + 0.1 * math.cos(5 * a + 3 * z))
                x, y = s * math.cos(a), s * math.sin(a)
            else:
                s = r * (1 + 0.1 * math.cos(5 * a + 3 * z) + 0.05 * math.cos(11 * a - 2 * z))
                if kind == "noisy":
                    s += 0.5 * (2 * math.pi * r / N) * (rng.random() - 0.5)
                x, y = 1.8 * s * math.cos(a), s * math.sin(a)
            f.write(f"{x!r} {y!r}\n")
        f.write("}\n")
