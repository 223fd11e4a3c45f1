#!/usr/bin/env python3
"""Probe `delone slice` + `delone reconstruct` + `delone check` on CSG meshes of known topology.

Written in session 20 by a helper (a probe of unseen inputs); see README.md here.
Usage: pip install numpy manifold3d; DELONE_BIN=target/release/delone PROBE_DIR=/tmp/probe \
       python3 scripts/csg_probe/run_probe.py [MESH-NAME ...]
"""
import json, os, subprocess, sys, time, shutil, math
from concurrent.futures import ThreadPoolExecutor
import numpy as np
import manifold3d as mf
from manifold3d import Manifold, CrossSection

# Working directory (meshes, outputs, results.json) and the binary under test.
ROOT = os.environ.get("PROBE_DIR", "/tmp/probe")
TOOL = os.environ.get("DELONE_BIN", f"{ROOT}/delone")
MD = f"{ROOT}/meshes"
OD = f"{ROOT}/out"
FD = f"{ROOT}/fails"
TIMEOUT = 120
for d in (MD, OD, FD):
    os.makedirs(d, exist_ok=True)

SEG = 64


def cyl(r, h, seg=SEG):  # centred cylinder along z
    return Manifold.cylinder(h, r, r, seg, True)


def box(x, y, z):
    return Manifold.cube([x, y, z], True)


def sph(r, seg=SEG):
    return Manifold.sphere(r, seg)


def torus(R, r, seg=SEG, seg2=24):
    circ = CrossSection.circle(r, seg2).translate([R, 0])
    return Manifold.revolve(circ, seg)


ROT = [(37.1234, 23.4567, 71.3894), (13.7, 61.29, 5.383), (81.17, 44.44, 29.9), (-22.3, 17.77, 53.1)]


def rot(m, k=0, t=(3.3, -1.7, 2.9)):
    return m.rotate(list(ROT[k % len(ROT)])).translate(list(t))


def shapes():
    S = {}
    # (manifold, expected shells as list of (genus, sign)), where sign +1 outward, -1 cavity
    b = box(10, 6, 4)
    h = cyl(1.0, 10)
    S["box_1hole"] = (rot(b - h, 0), [(1, 1)])
    S["box_2holes"] = (rot(b - h.translate([-2.5, 0, 0]) - h.translate([2.5, 0, 0]), 1), [(2, 1)])
    S["box_3holes"] = (rot(b - h.translate([-3, 0, 0]) - h - h.translate([3, 0, 0]), 2), [(3, 1)])
    S["box_3holes_axis"] = ((b - h.translate([-3, 0, 0]) - h - h.translate([3, 0, 0])).translate([0.3, 0.2, 0.1]), [(3, 1)])
    S["torus"] = (rot(torus(5, 1.5), 0), [(1, 1)])
    S["torus_flat_z"] = (torus(4, 1.0).translate([1.1, 2.2, 3.3]), [(1, 1)])
    S["torus_upright"] = (torus(4, 1.0).rotate([90, 0, 0]).translate([1.1, 2.2, 3.3]), [(1, 1)])
    S["two_tori"] = (rot(torus(3, 1) + torus(3, 1).translate([8.5, 0, 0]), 1), [(1, 1), (1, 1)])
    S["linked_tori"] = (rot(torus(3, 0.8) + torus(3, 0.8).rotate([90, 0, 0]).translate([3, 0, 0]), 2), [(1, 1), (1, 1)])
    S["sphere_cavity"] = (rot(sph(5) - sph(2.5).translate([0.7, -0.4, 0.3]), 3), [(0, 1), (0, -1)])
    S["box_cavity_ball"] = (rot((box(8, 8, 8) - box(5, 5, 5)) + sph(1.5), 0), [(0, 1), (0, -1), (0, 1)])
    S["three_spheres"] = (rot(sph(3) + sph(2.5).translate([3.5, 0, 0]) + sph(2.2).translate([1.5, 3, 1]), 1), [(0, 1)])
    S["two_spheres_apart"] = (rot(sph(2) + sph(3).translate([7, 1, 0]), 2), [(0, 1), (0, 1)])
    L = CrossSection.square([8, 2]) + CrossSection.square([2, 6])
    S["L_extrusion"] = (rot(Manifold.extrude(L, 3), 2), [(0, 1)])
    S["L_extrusion_axis"] = (Manifold.extrude(L, 3).translate([1, 1, 1]), [(0, 1)])
    S["pipe"] = (rot(cyl(3, 10) - cyl(2, 12), 3), [(1, 1)])
    S["pipe_axis_z"] = (cyl(3, 10) - cyl(2.2, 12), [(1, 1)])
    S["blind_hole"] = (rot(box(6, 6, 6) - cyl(1.5, 6).translate([0, 0, 1.5]), 0), [(0, 1)])
    S["pretzel"] = (rot(torus(3, 1) + torus(3, 1).translate([5.2, 0, 0]) + torus(3, 1).translate([10.4, 0, 0]), 1), [(3, 1)])
    P = box(20, 12, 1.2)
    for x in (-7, -3.5, 0, 3.5, 7):
        P = P - cyl(1.0, 3).translate([x, 0, 0])
    S["plate_5holes"] = (rot(P, 2), [(5, 1)])
    S["thin_plate_flat"] = (box(20, 20, 1).translate([0.5, 0.5, 0.5]), [(0, 1)])
    S["thin_plate_tilted"] = (rot(box(20, 20, 1), 3), [(0, 1)])
    S["thin_plate_2holes_vert"] = ((box(20, 1, 12) - cyl(2, 5).rotate([90, 0, 0]).translate([-5, 0, 0]) - cyl(2, 5).rotate([90, 0, 0]).translate([5, 0, 0])).rotate([0, 0, 17.3]), [(2, 1)])
    S["cone"] = (rot(Manifold.cylinder(8, 4, 0.0, 64, True), 0), [(0, 1)])
    S["cone_axis"] = (Manifold.cylinder(8, 4, 0.0, 64, False).translate([0.1, 0.1, 0.1]), [(0, 1)])
    S["horiz_hole"] = ((box(8, 6, 6) - cyl(1.5, 10).rotate([0, 90, 0])).translate([1, 2, 3]), [(1, 1)])
    S["horiz_hole_tilted_small"] = ((box(8, 6, 6) - cyl(1.5, 10).rotate([0, 90, 0])).rotate([0, 0, 33.3]).rotate([3.1, 0, 0]), [(1, 1)])
    S["cross_holes_2"] = (rot(box(6, 6, 6) - cyl(1.3, 8) - cyl(1.3, 8).rotate([90, 0, 0]), 1), [(3, 1)])
    S["cross_holes_3"] = (rot(box(6, 6, 6) - cyl(1.3, 8) - cyl(1.3, 8).rotate([90, 0, 0]) - cyl(1.3, 8).rotate([0, 90, 0]), 2), [(5, 1)])
    S["frame"] = (rot(box(10, 10, 2) - box(7, 7, 4), 3), [(1, 1)])
    S["washer_thin_flat"] = ((cyl(5, 0.5) - cyl(3, 1)).translate([0, 0, 0.3]), [(1, 1)])
    S["bowl"] = (rot(sph(5) - sph(4.3) - box(12, 12, 6).translate([0, 0, 4]), 0), [(0, 1)])
    # ---- additional, harder cases
    st = box(10, 10, 41).translate([0, 0, 20.5]) + box(16, 4, 20).translate([0, 0, 10])  # step top at z=20 (plane k=20 of N=40 on [0,41])
    S["step_on_plane"] = (st.translate([0.25, 0.5, 0]), [(0, 1)])
    S["torus_cavity"] = (rot(sph(7) - torus(3.5, 1.2), 1), [(0, 1), (1, -1)])
    S["nested_pipes"] = (rot((cyl(4, 8) - cyl(3.4, 9)) + (cyl(2.5, 8) - cyl(1.8, 9)), 2), [(1, 1), (1, 1)])
    helix = Manifold.extrude(CrossSection.circle(0.8, 24).translate([3, 0]), 12, 120, 720)
    S["helix"] = (rot(helix, 3), [(0, 1)])
    star = CrossSection([[(math.cos(2 * math.pi * i / 16) * (4 if i % 2 == 0 else 2), math.sin(2 * math.pi * i / 16) * (4 if i % 2 == 0 else 2)) for i in range(16)]])
    S["twisted_star"] = (Manifold.extrude(star, 8, 40, 90).translate([0.3, -0.2, 0.1]), [(0, 1)])
    comb = box(12, 2, 2)
    for x in (-5, -2.5, 0, 2.5, 5):
        comb = comb + box(1, 2, 6).translate([x, 0, 3])
    S["comb_teeth_up"] = (comb.translate([0.1, 0.2, 0.3]), [(0, 1)])
    S["comb_teeth_down"] = (comb.rotate([180, 0, 0]).translate([0.1, 0.2, 0.3]), [(0, 1)])
    t = np.linspace(0, 2 * np.pi, 121)[:-1]
    pts = np.stack([np.sin(t) + 2 * np.sin(2 * t), np.cos(t) - 2 * np.cos(2 * t), -np.sin(3 * t)], 1) * 2.0
    parts = []
    for i in range(len(pts)):
        a, b2 = pts[i], pts[(i + 1) % len(pts)]
        parts.append(Manifold.batch_hull([sph(0.6, 16).translate(list(a)), sph(0.6, 16).translate(list(b2))]))
    S["trefoil"] = (rot(Manifold.batch_boolean(parts, mf.OpType.Add), 0), [(1, 1)])
    S["stacked_gap"] = (rot(box(8, 8, 3) + box(8, 8, 3).translate([0, 0, 3.4]), 2, (0, 0, 0)), [(0, 1), (0, 1)])
    return S


def mesh_arrays(m):
    mm = m.to_mesh()
    V = np.asarray(mm.vert_properties)[:, :3].astype(float)
    F = np.asarray(mm.tri_verts).astype(np.int64)
    return V, F


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def components(V, F):
    """Connected components (by shared vertices); return list of (genus, volume, ntri)."""
    n = len(V)
    parent = np.arange(n)

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for f in F:
        ra, rb, rc = find(f[0]), find(f[1]), find(f[2])
        parent[rb] = ra
        parent[find(rc)] = ra
    roots = np.array([find(i) for i in range(n)])
    out = []
    froot = roots[F[:, 0]]
    for r in np.unique(froot):
        Fc = F[froot == r]
        vs = np.unique(Fc)
        e = np.sort(np.concatenate([Fc[:, [0, 1]], Fc[:, [1, 2]], Fc[:, [2, 0]]]), axis=1)
        E = len(np.unique(e, axis=0))
        chi = len(vs) - E + len(Fc)
        out.append({"genus": (2 - chi) // 2, "chi": int(chi), "volume": signed_volume(V, Fc), "ntri": int(len(Fc))})
    return out


def write_ply(path, V, F):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\n" % len(V))
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(F))
        for v in V:
            f.write("%.17g %.17g %.17g\n" % tuple(v))
        for t in F:
            f.write("3 %d %d %d\n" % tuple(t))


def read_ply(path):
    """Minimal PLY reader (ascii or binary_little_endian) for triangles."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header") + len(b"end_header")
    while data[end:end + 1] in (b"\r", b"\n"):
        end += 1
        if data[end - 1:end] == b"\n":
            break
    header = data[:end].decode("ascii", "replace").splitlines()
    fmt = None
    elems = []
    for line in header:
        p = line.split()
        if not p:
            continue
        if p[0] == "format":
            fmt = p[1]
        elif p[0] == "element":
            elems.append([p[1], int(p[2]), []])
        elif p[0] == "property":
            elems[-1][2].append(p[1:])
    body = data[end:]
    tmap = {"float": "f4", "float32": "f4", "double": "f8", "float64": "f8", "uchar": "u1", "uint8": "u1",
            "char": "i1", "int8": "i1", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
            "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2"}
    V = F = None
    if fmt == "ascii":
        toks = body.split()
        pos = 0
        for name, cnt, props in elems:
            rows = []
            for _ in range(cnt):
                row = []
                for pr in props:
                    if pr[0] == "list":
                        k = int(toks[pos]); pos += 1
                        row.append([float(t) for t in toks[pos:pos + k]]); pos += k
                    else:
                        row.append(float(toks[pos])); pos += 1
                rows.append(row)
            if name == "vertex":
                V = np.array([[r[0], r[1], r[2]] for r in rows], float)
            elif name == "face":
                F = np.array([r[0] for r in rows], np.int64)
    else:
        end_ch = "<" if "little" in fmt else ">"
        pos = 0
        for name, cnt, props in elems:
            if all(pr[0] != "list" for pr in props):
                dt = np.dtype([(pr[1], end_ch + tmap[pr[0]]) for pr in props])
                arr = np.frombuffer(body, dt, cnt, pos)
                pos += dt.itemsize * cnt
                if name == "vertex":
                    V = np.stack([arr["x"], arr["y"], arr["z"]], 1).astype(float)
            else:
                rows = []
                for _ in range(cnt):
                    row = []
                    for pr in props:
                        if pr[0] == "list":
                            ct = np.dtype(end_ch + tmap[pr[1]]); it = np.dtype(end_ch + tmap[pr[2]])
                            k = int(np.frombuffer(body, ct, 1, pos)[0]); pos += ct.itemsize
                            row.append(np.frombuffer(body, it, k, pos).tolist()); pos += it.itemsize * k
                        else:
                            t = np.dtype(end_ch + tmap[pr[0]]); pos += t.itemsize
                    rows.append(row[0])
                if name == "face":
                    F = np.array(rows, np.int64)
    return V, F


def run(cmd, timeout=TIMEOUT):
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr, time.time() - t0, False
    except subprocess.TimeoutExpired as e:
        return None, "", (e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")), time.time() - t0, True


def sig(shells):
    return sorted((int(g), int(s)) for g, s in shells)


def one_run(job):
    name, axis, N, meshpath, expected, vol0 = job
    tag = f"{name}_{axis}{N}"
    slc = f"{OD}/{tag}.slc"
    ply = f"{OD}/{tag}.ply"
    st = f"{OD}/{tag}.json"
    for p in (slc, ply, st):
        if os.path.exists(p):
            os.remove(p)
    r = {"mesh": name, "axis": axis, "N": N, "expected": expected}
    rc, so, se, dt, to = run([TOOL, "slice", meshpath, "-o", slc, "--planes", str(N), "--axis", axis])
    r["slice_rc"], r["slice_stderr"] = rc, se.strip().splitlines()[:3]
    rcmd = [TOOL, "reconstruct", slc, "-q", "-o", ply, "--stats", st]
    r["cmd"] = " ".join(rcmd)
    fails = []
    if rc != 0:
        r["fails"] = ["slice failed rc=%s" % rc]
        if rc is None or rc == 101 or rc < 0 or "panicked" in se:
            pass
        return r
    rc, so, se, dt, to = run(rcmd)
    r["rc"], r["wall"], r["timeout"] = rc, round(dt, 2), to
    lines = [l for l in se.strip().splitlines() if l.strip()]
    r["stderr_first"] = lines[0] if lines else ""
    r["stderr"] = lines[:8]
    r["stderr_error"] = next((l for l in lines if "error" in l.lower() or "panick" in l), "")
    if to:
        fails.append("timeout > %ds" % TIMEOUT)
    elif rc == 101 or rc < 0 or "panicked" in se:
        fails.append("crash rc=%s" % rc)
    stats = None
    if os.path.exists(st) and rc == 0:
        try:
            stats = json.load(open(st))
        except Exception as e:
            fails.append("bad stats json: %s" % e)
    if stats:
        r["shells"] = [(s.get("genus"), 1 if (s.get("volume") or 0) > 0 else -1) for s in stats.get("shells", [])]
        r["shell_vols"] = [s.get("volume") for s in stats.get("shells", [])]
        r["forced_places"] = stats.get("repairs", {}).get("forced_places")
        secs = stats.get("seconds", {})
        r["seconds"] = secs.get("total") if isinstance(secs, dict) else secs
        r["cross_sections"] = stats.get("cross_sections")
    if rc == 0 and os.path.exists(ply):
        crc, cso, cse, _, cto = run([TOOL, "check", ply, "--json"])
        r["check_rc"] = crc
        try:
            r["check"] = json.loads(cso)
        except Exception:
            r["check"] = cso.strip()[:500]
        if crc != 0:
            fails.append("check refused (rc=%s)" % crc)
        try:
            V, F = read_ply(ply)
            vol = signed_volume(V, F)
            r["volume"] = vol
            r["vol_rel_err"] = (vol - vol0) / vol0
            r["own_components"] = [(c["genus"], 1 if c["volume"] > 0 else -1) for c in components(V, F)]
        except Exception as e:
            r["ply_read_error"] = str(e)
        if N == 40 and "shells" in r and sig(r["shells"]) != sig(expected):
            fails.append("shells %s != expected %s" % (sig(r["shells"]), sig(expected)))
    elif rc == 0:
        fails.append("rc 0 but no output mesh")
    elif not to and rc not in (None, 101) and rc > 0:
        r["refusal"] = True
        if N == 40:
            r["refusal_at_40"] = True
            fails.append("refused at N=40 (no shells; expected %s)" % (sig(expected),))
    r["fails"] = fails
    if fails:
        for p in (slc, meshpath):
            if os.path.exists(p):
                shutil.copy(p, FD)
    print(tag, rc, r.get("shells"), r.get("forced_places"), r.get("vol_rel_err"), fails, r.get("stderr_first", "")[:100], flush=True)
    return r


def main():
    only = set(sys.argv[1:])
    S = shapes()
    meshes = {}
    for name, (m, exp) in S.items():
        if only and name not in only:
            continue
        div = 14
        m0 = m
        while m.num_tri() < 600:
            bb = m0.bounding_box()
            m = m0.refine_to_length(math.dist(bb[:3], bb[3:]) / div)
            div *= 1.5
        V, F = mesh_arrays(m)
        comps = components(V, F)
        got = sig([(c["genus"], 1 if c["volume"] > 0 else -1) for c in comps])
        path = f"{MD}/{name}.ply"
        write_ply(path, V, F)
        vol0 = signed_volume(V, F)
        meshes[name] = {"path": path, "expected": sig(exp), "euler_shells": got, "ntri": int(len(F)),
                        "volume": vol0, "manifold_volume": m.volume(), "manifold_genus": m.genus()}
        if got != sig(exp):
            print("WARNING construction/euler mismatch", name, got, exp)
        print(name, len(F), got, round(vol0, 3), flush=True)
    names = list(meshes)
    jobs = []
    for i, name in enumerate(names):
        axes = ["z"] + (["x" if i % 2 == 0 else "y"] if i % 3 == 0 else [])
        for ax in axes:
            for N in (10, 20, 40):
                mi = meshes[name]
                jobs.append((name, ax, N, mi["path"], mi["expected"], mi["volume"]))
    with ThreadPoolExecutor(2) as ex:
        results = list(ex.map(one_run, jobs))
    out = {"meshes": meshes, "runs": results}
    fn = f"{ROOT}/results.json" if not only else f"{ROOT}/results_partial.json"
    json.dump(out, open(fn, "w"), indent=1, default=str)
    fails = [r for r in results if r.get("fails")]
    print("\n==== SUMMARY: %d meshes, %d runs, %d failing runs" % (len(meshes), len(results), len(fails)))
    for r in fails:
        print("FAIL", r["mesh"], r["axis"], r["N"], r["fails"], r.get("stderr_first", "")[:150])
    for r in results:
        if r.get("refusal"):
            print("REFUSAL", r["mesh"], r["axis"], r["N"], r.get("stderr_first", "")[:150])


if __name__ == "__main__":
    main()
