#!/usr/bin/env python3
"""Slice every mesh of gen.py's manifest, reconstruct with the PSM, and judge the result.

usage: run.py [OUT_DIR] [NAME_FILTER]      (default /tmp/oprobe, all cases)
env: DELONE_BIN (default /tmp/oprobe/delone), JOBS (default: 2, or 1 when the 1-minute load
     is above 1.5), TIMEOUT (120 s), NQ (query points per surface, 50000), NT (extra
     target samples, 100000)
reads OUT_DIR/manifest.json; writes OUT_DIR/runs/<case>_<axis><N>.{slc,ply,json,err},
OUT_DIR/results.json, and copies failing .slc files to OUT_DIR/fails/.
"""
import json
import multiprocessing as mp
import os
import shutil
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common as C  # noqa: E402

PLANES = [20, 30, 45, 60]
NQ = int(os.environ.get("NQ", "50000"))
NT = int(os.environ.get("NT", "100000"))


def judge(rec, expected):
    o = rec["outcome"]
    if o in ("panic", "timeout", "refused", "check_fail"):
        return o
    if rec.get("shells") != expected:
        return "topology"
    return "pass"


def run_case(args):
    case, out, x_too = args
    rng = np.random.default_rng(case["seed"] + 7)
    V0, F0 = C.read_ply(case["path"])
    vol0 = C.signed_volume(V0, F0)
    orig_target = C.Target(V0, F0, NT, rng)
    orig_pts = C.sample_surface(V0, F0, NQ, rng)
    recs = []
    for axis in ["z"] + (["x"] if x_too else []):
        ai = C.AXES[axis]
        for n in PLANES:
            tag = "%s_%s%d" % (case["name"], axis, n)
            base = os.path.join(out, "runs", tag)
            slc = base + ".slc"
            p = subprocess.run([C.DELONE, "slice", case["path"], "-o", slc, "--planes", str(n), "--axis", axis],
                               capture_output=True, text=True)
            rec = dict(case=case["name"], axis=axis, planes=n, tag=tag, expected=case["expected"])
            if p.returncode != 0:
                rec.update(outcome="slice_failed", verdict="slice_failed", stderr=p.stderr)
                recs.append(rec)
                continue
            hs = C.level_heights(slc, axis)
            lo, hi = float(hs.min()), float(hs.max())
            spacing = (hi - lo) / (len(hs) - 1)
            rec.update(levels=len(hs), lo=lo, hi=hi, spacing=spacing, max_gap=float(np.diff(np.sort(hs)).max()))
            r = C.run_reconstruct(slc, base + ".ply", base + ".json")
            with open(base + ".err", "w") as fh:
                fh.write(r.get("stderr") or "")
            rec["outcome"] = r["outcome"]
            rec["rc"] = r.get("rc")
            rec["wall"] = r["wall"]
            rec["stderr_first"] = C.first_line(r.get("stderr"))
            rec["stderr"] = (r.get("stderr") or "")[:2000]
            st = r.get("stats")
            if st:
                rec["shells"] = C.shells_key_from_stats(st)
                rec["shells_detail"] = st.get("shells")
                rec["seconds"] = st.get("seconds", {}).get("total")
                rec["measures"] = st.get("measures")
                rec["repairs"] = {k: v for k, v in (st.get("repairs") or {}).items() if v and k != "rounds"}
                rec["repair_rounds"] = (st.get("repairs") or {}).get("rounds")
                rec["internal_points_fallback"] = st.get("internal_points_fallback")
                rec["output_faces"] = st.get("output_faces")
            if "check_components" in r:
                rec["check_problems"] = r.get("check_problems")
                ck = sorted([int(c["genus"]), bool(c["signed_volume"] < 0)] for c in r["check_components"])
                rec["check_shells"] = ck
                rec["stats_check_agree"] = (ck == rec.get("shells"))
            rec["verdict"] = judge(rec, case["expected"])
            # geometry, whenever a mesh was written
            if r["outcome"] in ("ok_written", "check_fail") and os.path.exists(base + ".ply"):
                try:
                    V1, F1 = C.read_ply(base + ".ply")
                    vol1 = C.signed_volume(V1, F1)
                    volc = C.clipped_volume(V0, F0, ai, lo, hi)
                    rec["volume"] = dict(
                        recon=vol1, original=vol0, original_clipped=volc,
                        rel_err_clipped=(vol1 - volc) / volc, ratio_raw=vol1 / vol0,
                    )
                    rt = C.Target(V1, F1, NT, rng)
                    rec_pts = C.sample_surface(V1, F1, NQ, rng)
                    # the caps: points of the reconstruction on the first or last plane
                    tol = 1e-9 * max(1.0, abs(lo), abs(hi))
                    oncap = (np.abs(rec_pts[:, ai] - lo) <= tol) | (np.abs(rec_pts[:, ai] - hi) <= tol)
                    d_ra, m_ra = orig_target.hausdorff_from(rec_pts)
                    inner = rec_pts[~oncap]
                    dd = orig_target.distances(inner)
                    d_ro, m_ro = float(dd.max()), float(dd.mean())
                    worst = inner[int(np.argmax(dd))]
                    rec["worst_rec_point_level_pos"] = float((worst[ai] - lo) / spacing)
                    inside = (orig_pts[:, ai] >= lo) & (orig_pts[:, ai] <= hi)
                    d_or_c, m_or_c = rt.hausdorff_from(orig_pts[inside])
                    d_or_a, m_or_a = rt.hausdorff_from(orig_pts)
                    rec["hausdorff"] = dict(
                        rec_to_orig=d_ro, rec_to_orig_with_caps=d_ra, cap_sample_fraction=float(oncap.mean()),
                        orig_to_rec_clipped=d_or_c, orig_to_rec_all=d_or_a,
                        mean_rec_to_orig=m_ro, mean_orig_to_rec_clipped=m_or_c,
                        sym_clipped=max(d_ro, d_or_c), sym_all=max(d_ra, d_or_a),
                        sym_clipped_per_spacing=max(d_ro, d_or_c) / spacing,
                        sym_all_per_spacing=max(d_ra, d_or_a) / spacing,
                        rec_to_orig_per_spacing=d_ro / spacing,
                        orig_to_rec_clipped_per_spacing=d_or_c / spacing,
                    )
                except Exception as e:  # noqa: BLE001
                    rec["geometry_error"] = repr(e)
            if rec["verdict"] != "pass":
                os.makedirs(os.path.join(out, "fails"), exist_ok=True)
                shutil.copy(slc, os.path.join(out, "fails", tag + ".slc"))
            recs.append(rec)
            hd = rec.get("hausdorff", {}).get("sym_clipped_per_spacing")
            ve = rec.get("volume", {}).get("rel_err_clipped")
            print("%-26s %-10s %6.1fs  shells %s%s%s" % (
                tag, rec["verdict"], rec["wall"], rec.get("shells"),
                "" if hd is None else "  hd/sp %.2f" % hd,
                "" if ve is None else "  dV %+.4f" % ve), flush=True)
            if rec["verdict"] != "pass" and rec["stderr_first"]:
                print("    stderr: %s" % rec["stderr_first"][:200], flush=True)
    return recs


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/oprobe"
    filt = sys.argv[2] if len(sys.argv) > 2 else ""
    man = json.load(open(os.path.join(out, "manifest.json")))
    cases = man["cases"]
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    load1 = os.getloadavg()[0]
    jobs = int(os.environ.get("JOBS", "1" if load1 > 1.5 else "2"))
    print("load %.2f -> %d job(s); binary %s" % (load1, jobs, C.DELONE), flush=True)
    work = [(c, out, i % 3 == 0) for i, c in enumerate(cases) if filt in c["name"]]
    t0 = time.time()
    recs = []
    if jobs == 1:
        for w in work:
            recs += run_case(w)
    else:
        with mp.Pool(jobs) as pool:
            for rs in pool.imap_unordered(run_case, work):
                recs += rs
    dt = time.time() - t0
    recs.sort(key=lambda r: (r["case"], r["axis"], r["planes"]))
    res = dict(binary=C.DELONE, jobs=jobs, load_at_start=load1, wall_seconds=dt, planes=PLANES,
               nq=NQ, nt=NT, timeout=C.TIMEOUT, records=recs)
    name = "results.json" if not filt else "results_%s.json" % filt
    with open(os.path.join(out, name), "w") as fh:
        json.dump(res, fh, indent=1)
    nf = sum(r["verdict"] != "pass" for r in recs)
    print("%d runs, %d not pass, %.0f s" % (len(recs), nf, dt))


if __name__ == "__main__":
    main()
