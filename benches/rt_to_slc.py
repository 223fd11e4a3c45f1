"""An ROI of a DICOM RT Structure Set written as SLC 0, each contour edge cut into K equal parts.

Usage: python3 benches/rt_to_slc.py RTSTRUCT.dcm ROI K out.slc   (needs `pip install pydicom`)
then   /usr/bin/time ./target/release/delone reconstruct out.slc -q -o out.ply --stats s.json

K = 1 gives the ROI's own points (the same stack as `delone reconstruct RTSTRUCT.dcm --roi
ROI`, read through SLC); K = 2, 4 put K - 1 points a + j/K (b - a) on every edge ab, so the
stack keeps its levels and shapes and gets K times the points (benches/README.md, session 12).
"""
import sys
from collections import defaultdict

import pydicom

path, roi, k, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
ds = pydicom.dcmread(path)
numbers = [r.ROINumber for r in ds.StructureSetROISequence if r.ROIName == roi]
if len(numbers) != 1:
    sys.exit(f"{len(numbers)} ROIs named {roi!r}")
levels = defaultdict(list)
for item in ds.ROIContourSequence:
    if item.ReferencedROINumber != numbers[0]:
        continue
    for c in item.ContourSequence:
        d = [float(v) for v in c.ContourData]
        pts = [(d[i], d[i + 1]) for i in range(0, len(d), 3)]
        cut = []
        for i, a in enumerate(pts):
            b = pts[(i + 1) % len(pts)]
            cut.extend((a[0] + j / k * (b[0] - a[0]), a[1] + j / k * (b[1] - a[1])) for j in range(k))
        levels[d[2]].append(cut)
with open(out, "w") as f:
    f.write(f"SLC 0\nS {len(levels)}\n")
    for z in sorted(levels):
        f.write(f"v {sum(len(c) for c in levels[z])} z {z!r}\n")
        for c in levels[z]:
            f.write("{\n" + "".join(f"{x!r} {y!r}\n" for x, y in c) + "}\n")
