#!/usr/bin/env python3
"""Markdown summary of results.json (+ repro.json, manifest.json) -> OUT_DIR/summary.md.

usage: summarize.py [OUT_DIR] [EXTRA_NOTES_FILE]
"""
import json
import os
import re
import subprocess
import sys
from collections import Counter, defaultdict

import numpy as np

VERDICTS = ["pass", "topology", "check_fail", "refused", "timeout", "panic", "slice_failed"]


def fmt(x, p=3):
    return "-" if x is None else ("%.*f" % (p, x))


def stat_line(vals, p=3):
    v = np.array([x for x in vals if x is not None], float)
    if len(v) == 0:
        return "-", "-", "-"
    return fmt(float(np.median(v)), p), fmt(float(np.max(v)), p), str(len(v))


def note_kind(line):
    line = re.sub(r"^delone: (note|error): ", "", line)
    line = re.sub(r"/\S+\.slc: ", "", line)
    line = re.sub(r"\d+(\.\d+)?", "N", line)
    return line[:90]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/oprobe"
    res = json.load(open(os.path.join(out, "results.json")))
    man = json.load(open(os.path.join(out, "manifest.json")))
    rp = os.path.join(out, "repro.json")
    repro = {it["tag"]: it for it in json.load(open(rp))["items"]} if os.path.exists(rp) else {}
    recs = res["records"]
    L = []
    L.append("# Organic-mesh probe of `delone reconstruct --method psm`\n")
    L.append("Binary: `%s` (copy of /tmp/main-target/release/delone). %d meshes from "
             "`scripts/organic_probe/gen.py` (marching cubes at %d cells along the longest side, "
             "random rotation); %d meshes dropped at generation (no matching topology after retries); "
             "%d generated meshes refused by `delone check` (retried with the next seed). "
             "%d runs (%d job(s), load %.2f at start), %.0f s wall for run.py%s.\n" % (
                 res["binary"], len(man["cases"]), man.get("res", 0), len(man.get("rejected", [])),
                 len(man.get("check_refusals", [])), len(recs), res["jobs"], res["load_at_start"],
                 res["wall_seconds"],
                 "" if not repro else ", %.0f s for repro.py" % json.load(open(rp))["seconds"]))
    if len(sys.argv) > 2 and os.path.exists(sys.argv[2]):
        L.append(open(sys.argv[2]).read().strip() + "\n")

    # --- counts
    L.append("## Outcomes per plane count\n")
    planes = sorted({r["planes"] for r in recs})
    hdr = "| axis | planes | runs | " + " | ".join(VERDICTS) + " |"
    L.append(hdr)
    L.append("|" + "---|" * (3 + len(VERDICTS)))
    for axis in ("z", "x", "all"):
        for n in planes + ["all"]:
            rs = [r for r in recs if (axis == "all" or r["axis"] == axis) and (n == "all" or r["planes"] == n)]
            if not rs:
                continue
            c = Counter(r["verdict"] for r in rs)
            L.append("| %s | %s | %d | %s |" % (axis, n, len(rs), " | ".join(str(c.get(v, 0)) for v in VERDICTS)))
    L.append("")
    L.append("Verdicts: panic (exit 101 or \"panicked\" in stderr), timeout (%.0f s), refused (other "
             "non-zero exit), check_fail (mesh written but `delone check` refuses it), topology "
             "(sorted (genus, volume<0) per shell from --stats differs from the mesh's), pass.\n"
             % res["timeout"])

    # --- failures
    fails = [r for r in recs if r["verdict"] != "pass"]
    L.append("## Failures (%d)\n" % len(fails))
    if fails:
        L.append("| run | verdict | expected | got | clipped original | --method auto | reproducer (levels) |")
        L.append("|---|---|---|---|---|---|---|")
        for r in fails:
            it = repro.get(r["tag"], {})
            au = it.get("auto", {})
            austr = "-" if not au else "%s%s%s" % (
                au["outcome"], " (check ok)" if au.get("check_ok") else "",
                "" if not au.get("shells") else ", shells %s" % au["shells"])
            w = it.get("windows") or []
            rstr = "none of 2-8 levels" if it and not w else ("-" if not it else "`%s` (%d)" % (
                w[0]["path"], w[0]["last"] - w[0]["first"] + 1))
            L.append("| %s | %s | %s | %s | %s | %s | %s |" % (
                r["tag"], r["verdict"], r["expected"], r.get("shells", "-"), it.get("clipped_expected", "-"),
                austr, rstr))
        L.append("")
        L.append("First line of stderr of each failing run (cut at 300 characters):\n")
        for r in fails:
            s = r.get("stderr_first") or ""
            L.append("- `%s`: %s" % (r["tag"], (s[:300] + (" …" if len(s) > 300 else "")) or "(empty)"))
            errp = os.path.join(out, "runs", r["tag"] + ".err")
            full = open(errp).read() if os.path.exists(errp) else (r.get("stderr") or "")
            el = next((l for l in full.splitlines() if l.startswith("delone: error")), None)
            if el and el.strip() != s:
                L.append("  - error line: %s" % (el[:300] + (" …" if len(el) > 300 else "")))
            if r.get("repairs"):
                L.append("  - stats repairs: %s" % json.dumps(r["repairs"]))
            if r.get("check_problems"):
                L.append("  - check problems: %s" % json.dumps(r["check_problems"]))
            it = repro.get(r["tag"])
            if it and it.get("windows"):
                w = it["windows"][0]
                try:
                    info = subprocess.run([os.environ.get("DELONE_BIN", "/tmp/oprobe/delone"), "info", w["path"]],
                                          capture_output=True, text=True).stdout.splitlines()
                    cl = next((l for l in info if l.startswith("contours:")), "")
                except OSError:
                    cl = ""
                if cl:
                    L.append("  - reproducer `%s`: %s" % (os.path.basename(w["path"]), cl))
                extra = ""
                if "shells" in w:
                    extra = (" window shells %s vs clipped original %s (genus/shells/cavities off by %s; "
                             "full run off by %s); window repairs %s") % (
                        w["shells"], w["clipped_expected"], w.get("deltas"), it.get("full_deltas"),
                        json.dumps(w.get("repairs")))
                L.append("  - reproducer levels %d-%d (%d window(s) of that size fail%s):%s window stderr: %s" % (
                    w["first"], w["last"], len(it["windows"]), "; more not searched" if len(it["windows"]) >= 5 else "",
                    extra, (w.get("stderr_error") or w.get("stderr_first") or "")[:200]))
            if it and it.get("auto"):
                au = it["auto"]
                L.append("  - --method auto: %s, method in stats %s, stderr: %s" % (
                    au["outcome"] + (" (check ok)" if au.get("check_ok") else ""), au.get("method_used"),
                    (au.get("stderr_first") or "")[:200]))
                if au.get("stderr_error"):
                    L.append("    - auto error line: %s" % au["stderr_error"][:300])
        L.append("")

    # --- geometry of passing runs
    ok = [r for r in recs if r["verdict"] == "pass" and "hausdorff" in r]
    L.append("## Geometry of passing runs (%d)\n" % len(ok))
    L.append("Relative volume error against the original clipped between the first and last plane "
             "(exact, by the divergence theorem), raw ratio against the whole original, and the "
             "symmetric Hausdorff distance over the spacing: reconstruction→original over "
             "reconstruction points off the two end planes (the end caps are excluded: they lie at "
             "about one spacing from the original's ends), original→reconstruction over original "
             "points between the end planes; `all` = with the caps and all original points. %d "
             "samples per surface, exact point-to-triangle distances to candidate triangles.\n" % res["nq"])
    L.append("| axis | planes | n | median dV/V | max abs dV/V | median ratio raw | median HD/sp | max HD/sp | "
             "median rec→orig/sp | max rec→orig/sp | median orig→rec/sp | max orig→rec/sp | median HD_all/sp | "
             "median s | max s |")
    L.append("|" + "---|" * 15)
    for axis in ("z", "x", "all"):
        for n in planes + ["all"]:
            rs = [r for r in ok if (axis == "all" or r["axis"] == axis) and (n == "all" or r["planes"] == n)]
            if not rs:
                continue
            dv = [r["volume"]["rel_err_clipped"] for r in rs]
            row = [axis, str(n), str(len(rs)),
                   "%+.5f" % float(np.median(dv)), "%.5f" % float(np.max(np.abs(dv))),
                   "%.4f" % float(np.median([r["volume"]["ratio_raw"] for r in rs]))]
            for key in ("sym_clipped_per_spacing",):
                m, x, _ = stat_line([r["hausdorff"][key] for r in rs], 2)
                row += [m, x]
            for key in ("rec_to_orig_per_spacing", "orig_to_rec_clipped_per_spacing"):
                m, x, _ = stat_line([r["hausdorff"][key] for r in rs], 2)
                row += [m, x]
            row.append(stat_line([r["hausdorff"]["sym_all_per_spacing"] for r in rs], 2)[0])
            m, x, _ = stat_line([r.get("seconds") for r in rs], 2)
            row += [m, x]
            L.append("| " + " | ".join(row) + " |")
    L.append("")
    # worst cases
    worst_v = sorted(ok, key=lambda r: -abs(r["volume"]["rel_err_clipped"]))[:5]
    L.append("Largest volume errors (passing): " + "; ".join(
        "%s %+.4f" % (r["tag"], r["volume"]["rel_err_clipped"]) for r in worst_v) + "\n")
    worst_h = sorted(ok, key=lambda r: -r["hausdorff"]["sym_clipped_per_spacing"])[:8]
    L.append("Largest HD/spacing (passing): " + "; ".join(
        "%s %.2f (rec→orig %.2f at level position %.2f, orig→rec %.2f)" % (
            r["tag"], r["hausdorff"]["sym_clipped_per_spacing"], r["hausdorff"]["rec_to_orig_per_spacing"],
            r.get("worst_rec_point_level_pos", float("nan")), r["hausdorff"]["orig_to_rec_clipped_per_spacing"])
        for r in worst_h) + "\n")
    # per family
    fam = defaultdict(list)
    for r in ok:
        fam[re.sub(r"_\d+$", "", r["case"])].append(r)
    L.append("Per shape family (passing runs): median / max HD/sp, max abs dV/V\n")
    L.append("| family | n | median HD/sp | max HD/sp | max abs dV/V |")
    L.append("|---|---|---|---|---|")
    for k in sorted(fam):
        rs = fam[k]
        m, x, _ = stat_line([r["hausdorff"]["sym_clipped_per_spacing"] for r in rs], 2)
        L.append("| %s | %d | %s | %s | %.4f |" % (k, len(rs), m, x,
                                                    max(abs(r["volume"]["rel_err_clipped"]) for r in rs)))
    L.append("")
    # notes on passing runs
    notes = Counter()
    nrun = 0
    for r in recs:
        if r["verdict"] != "pass":
            continue
        lines = [l for l in (r.get("stderr") or "").splitlines() if l.strip()]
        if lines:
            nrun += 1
        for l in lines:
            notes[note_kind(l)] += 1
    L.append("## Notes printed on passing runs\n")
    L.append("%d of %d passing runs printed something on stderr. Kinds (numbers replaced by N):\n" % (
        nrun, sum(r["verdict"] == "pass" for r in recs)))
    for k, v in notes.most_common():
        L.append("- %d× %s" % (v, k))
    rep = Counter()
    for r in recs:
        if r["verdict"] == "pass" and r.get("repairs"):
            for k in r["repairs"]:
                rep[k] += 1
    L.append("\nPassing runs with a nonzero stats `repairs` field (runs per field): %s\n" % (
        ", ".join("%s %d" % kv for kv in rep.most_common()) or "none"))
    dis = [r["tag"] for r in recs if r.get("stats_check_agree") is False]
    L.append("Runs where the stats shells and `delone check` components disagree: %s\n" % (", ".join(dis) or "none"))
    with open(os.path.join(out, "summary.md"), "w") as fh:
        fh.write("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
