#!/usr/bin/env python3
import json, subprocess, os, sys, time
from concurrent.futures import ThreadPoolExecutor
# Usage: run.py MANIFEST [NAME-FILTER [RESULTS.json]]; the binary is $DELONE_BIN (default
# target/release/delone), outputs go beside the manifest in out/.
BIN = os.environ.get('DELONE_BIN', 'target/release/delone')
OUTD = None

def run_one(m):
    global OUTD
    if OUTD is None:
        OUTD = os.path.join(os.path.dirname(os.path.abspath(m['path'])), '..', 'out')
        os.makedirs(OUTD, exist_ok=True)
    name = m['name']
    ply = os.path.join(OUTD, name + '.ply'); st = os.path.join(OUTD, name + '.json')
    for f in (ply, st):
        if os.path.exists(f): os.remove(f)
    t0 = time.time()
    try:
        p = subprocess.run(['timeout', '120', BIN, 'reconstruct', m['path'], '-q', '-o', ply, '--stats', st],
                           capture_output=True, text=True)
        rc = p.returncode; err = p.stderr
    except Exception as e:
        rc = -1; err = str(e)
    dt = time.time() - t0
    r = dict(name=name, rc=rc, err=err[-2000:], secs=dt, exp=m['shells'], expvol=m['volume'])
    if rc == 124: r['status'] = 'TIMEOUT'
    if 'panicked' in err: r['status'] = 'PANIC'
    if os.path.exists(st):
        s = json.load(open(st))
        r['shells'] = [(sh['genus'], sh['volume']) for sh in s.get('shells', [])]
        r['measures'] = s.get('measures'); r['repairs'] = s.get('repairs'); r['xs'] = s.get('cross_sections')
        r['notes_internal_fallback'] = s.get('internal_points_fallback')
    if os.path.exists(ply):
        c = subprocess.run([BIN, 'check', '--json', ply], capture_output=True, text=True)
        try:
            cj = json.loads(c.stdout)
            r['check_ok'] = cj['ok']
            r['comps'] = [(co['genus'], co['signed_volume'], co['nesting_depth'], co['closed'], co['manifold']) for co in cj['components']]
        except Exception as e:
            r['check_ok'] = None; r['check_err'] = c.stdout[-500:] + c.stderr[-500:]
    return r

def judge(r):
    fails = []
    if r.get('status'): fails.append(r['status'])
    if r['rc'] != 0 and not r.get('status'): fails.append(f"rc={r['rc']}")
    if 'comps' not in r:
        fails.append('no mesh')
        return fails
    exp = sorted((g, bool(c)) for g, c in r['exp'])
    got = sorted((g, v < 0) for g, v, d, cl, mf in r['comps'])
    if exp != got: fails.append('topology')
    if r.get('check_ok') is False: fails.append('check')
    if 'shells' in r:
        sg = sorted((g, v < 0) for g, v in r['shells'])
        if sg != got: fails.append('stats!=check')
    if r['expvol'] is not None and 'measures' in r:
        v = r['measures']['volume']
        if abs(v - r['expvol']) > 1e-3 * abs(r['expvol']): fails.append(f"volume {v} vs {r['expvol']}")
    return fails

if __name__ == '__main__':
    man = json.load(open(sys.argv[1] if len(sys.argv) > 1 else 'topology-sweep/manifest.json'))
    if len(sys.argv) > 2:
        man = [m for m in man if sys.argv[2] in m['name']]
    res = []
    with ThreadPoolExecutor(2) as ex:
        for r in ex.map(run_one, man):
            r['fails'] = judge(r)
            res.append(r)
    json.dump(res, open(sys.argv[3] if len(sys.argv) > 3 else 'topology-sweep/results.json', 'w'), indent=0)
    nf = sum(1 for r in res if r['fails'])
    print(len(res), 'run', nf, 'fail')
