"""The PSM benchmark stack of benches/README.md (session 4): L levels x N points of the wobbly
sphere of benches/psm.rs, r = sqrt(1 - z^2) (1 + 0.1 cos(5 phi + 3 z)), golden-angle phase per
level, written as SLC 0.  Usage: python3 benches/wobbly_stack.py L N out.slc, then
/usr/bin/time ./target/release/delone reconstruct out.slc -q -o out.ply --stats s.json"""
import math, sys
L, N, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
g = 2.399963229728653
with open(path, 'w') as f:
    f.write(f"SLC 0\nS {L}\n")
    for k in range(L):
        z = -1.0 + 2.0 * (k + 0.5) / L
        r = math.sqrt(1 - z * z)
        f.write(f"v {N} z {z!r}\n{{\n")
        for i in range(N):
            a = k * g + 2 * math.pi * i / N
            s = r * (1 + 0.1 * math.cos(5 * a + 3 * z))
            f.write(f"{s*math.cos(a)!r} {s*math.sin(a)!r}\n")
        f.write("}\n")
