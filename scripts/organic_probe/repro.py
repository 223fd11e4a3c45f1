#!/usr/bin/env python3
"""For every run of results.json that did not pass: re-run it with --method auto, compute
the topology of the original mesh clipped between the first and last plane, and cut a
minimal window of 2-4 consecutive levels that still fails.

usage: repro.py [OUT_DIR]     (default /tmp/oprobe; needs trimesh, shapely, rtree,
                               mapbox_earcut for the clipped topology)
writes OUT_DIR/repro/<tag>_L<i>-<j>.slc (levels i..j, 0-based, of the failing file),
OUT_DIR/repro.json.

A window "still fails" when its reconstruction has the same outcome as the full run (panic,
timeout, refusal, or a written mesh that `delone check` refuses); for a shells/genus
mismatch, when the window's reconstruction differs from the original mesh clipped (and
capped) between the window's first and last plane in the same direction as the full run
differs from the original: for at least one of (total genus, number of shells, number of
cavities) that the full run got wrong, the window's is off from the clipped original's
with the same sign. When no window of 2-4 levels fails, windows of 5-8 levels are tried.
"""
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402

WIN_TIMEOUT = float(os.environ.get("WIN_TIMEOUT", "60"))
MAX_HITS = 5


def clipped_topology(mesh, axis, lo, hi):
    """Shells [(genus, cavity)] of the solid of `mesh` (trimesh) clipped to lo<=x_axis<=hi."""
    import trimesh

    n = np.zeros(3)
    n[C.AXES[axis]] = 1.0
    a = trimesh.intersections.slice_mesh_plane(mesh, n, n * lo, cap=True)
    a = trimesh.intersections.slice_mesh_plane(a, -n, n * hi, cap=True)
    a.merge_vertices()
    out = []
    for comp in a.split(only_watertight=False):
        chi = comp.euler_number
        out.append([int((2 - chi) // 2), bool(comp.volume < 0)])
    ok = bool(a.is_watertight)
    return sorted(out), ok


def deltas(got, exp):
    return (sum(g for g, _ in got) - sum(g for g, _ in exp), len(got) - len(exp),
            sum(1 for _, c in got if c) - sum(1 for _, c in exp if c))


def same_direction(full, win):
    return any(f != 0 and np.sign(w) == np.sign(f) for f, w in zip(full, win))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/oprobe"
    import trimesh

    res = json.load(open(os.path.join(out, "results.json")))
    man = {c["name"]: c for c in json.load(open(os.path.join(out, "manifest.json")))["cases"]}
    rdir = os.path.join(out, "repro")
    wdir = os.path.join(out, "repro_work")
    os.makedirs(rdir, exist_ok=True)
    os.makedirs(wdir, exist_ok=True)
    fails = [r for r in res["records"] if r["verdict"] != "pass"]
    meshes = {}
    report = []
    t00 = time.time()
    for r in fails:
        tag = r["tag"]
        slc = os.path.join(out, "fails", tag + ".slc")
        case = man[r["case"]]
        if case["name"] not in meshes:
            meshes[case["name"]] = trimesh.load(case["path"], process=False)
        mesh = meshes[case["name"]]
        item = dict(tag=tag, verdict=r["verdict"], stderr_first=r.get("stderr_first"), shells=r.get("shells"),
                    expected=r["expected"], repairs=r.get("repairs"))
        # the original clipped between the first and last plane
        try:
            item["clipped_expected"], item["clipped_watertight"] = clipped_topology(mesh, r["axis"], r["lo"], r["hi"])
        except Exception as e:  # noqa: BLE001
            item["clipped_error"] = repr(e)
        # --method auto
        a = C.run_reconstruct(slc, os.path.join(wdir, tag + "_auto.ply"), os.path.join(wdir, tag + "_auto.json"),
                              method="auto")
        item["auto"] = dict(outcome=a["outcome"], check_ok=a.get("check_ok"), rc=a.get("rc"),
                            stderr_first=C.first_line(a.get("stderr")), stderr_error=C.error_line(a.get("stderr")),
                            wall=a["wall"],
                            method_used=(a.get("stats") or {}).get("method"),
                            shells=C.shells_key_from_stats(a["stats"]) if a.get("stats") else None)
        # windows
        mode, levels = C.split_slc(open(slc).read())
        hs = C.level_heights(slc, r["axis"])
        hits = []
        tried = 0
        full_d = deltas(r.get("shells") or [], r["expected"]) if r["verdict"] == "topology" else None
        item["full_deltas"] = full_d
        for w in (2, 3, 4, 5, 6, 7, 8):
            for s in range(0, len(levels) - w + 1):
                wl = levels[s : s + w]
                wslc = os.path.join(wdir, "%s_L%d-%d.slc" % (tag, s, s + w - 1))
                with open(wslc, "w") as fh:
                    fh.write(C.join_slc(mode, wl))
                wr = C.run_reconstruct(wslc, wslc[:-4] + ".ply", wslc[:-4] + ".json", timeout=WIN_TIMEOUT)
                tried += 1
                lo, hi = float(min(hs[s : s + w])), float(max(hs[s : s + w]))
                hit = None
                if r["verdict"] in ("panic", "timeout", "refused", "check_fail"):
                    if wr["outcome"] == r["verdict"]:
                        hit = dict(first=s, last=s + w - 1, stderr_first=C.first_line(wr.get("stderr")),
                                   stderr_error=C.error_line(wr.get("stderr")))
                elif r["verdict"] == "topology" and wr["outcome"] == "ok_written" and wr.get("stats"):
                    got = C.shells_key_from_stats(wr["stats"])
                    try:
                        exp, wt = clipped_topology(mesh, r["axis"], lo, hi)
                    except Exception as e:  # noqa: BLE001
                        exp, wt = None, repr(e)
                    if exp is not None and got != exp and same_direction(full_d, deltas(got, exp)):
                        rep = {k: v for k, v in (wr["stats"].get("repairs") or {}).items() if v and k != "rounds"}
                        hit = dict(first=s, last=s + w - 1, shells=got, clipped_expected=exp,
                                   deltas=deltas(got, exp),
                                   clipped_watertight=wt, repairs=rep,
                                   stderr_first=C.first_line(wr.get("stderr")))
                if hit:
                    hits.append(hit)
                    if len(hits) == 1:
                        dst = os.path.join(rdir, "%s_L%d-%d.slc" % (tag, s, s + w - 1))
                        with open(dst, "w") as fh:
                            fh.write(C.join_slc(mode, wl))
                        hit["path"] = dst
                    if len(hits) >= MAX_HITS:
                        break
            if hits:
                item["window_levels"] = w
                break
        item["windows_tried"] = tried
        item["windows"] = hits
        report.append(item)
        print("%-26s %-9s auto: %-10s check_ok=%s  windows: %s" % (
            tag, r["verdict"], item["auto"]["outcome"], item["auto"]["check_ok"],
            ", ".join("L%d-%d" % (h["first"], h["last"]) for h in hits) or "none of 2-8 levels"), flush=True)
    with open(os.path.join(out, "repro.json"), "w") as fh:
        json.dump(dict(items=report, seconds=time.time() - t00), fh, indent=1)


if __name__ == "__main__":
    main()
