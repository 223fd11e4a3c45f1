#!/usr/bin/env python3
"""Run `delone reconstruct` on every case of a voxel-sweep manifest and judge it.

Usage: run.py MANIFEST OUTJSON [NAME-FILTER]   (REJUDGE=1: judge OUTJSON's records again)
The binary is $DELONE_BIN (default /tmp/s19/delone_cur); meshes and stats go to out/ beside
the manifest; two cases run at a time ($JOBS).  A case fails on a panic, a time-out (120 s),
a refusal (non-zero exit), a mesh `delone check` refuses, and, where the manifest has an
expected topology (`exp`), shells other than expected (compared as the sorted multiset of
(genus, volume < 0) of the stats' shells; also when the stats and the check disagree).
Prints a summary by failure kind, shape and contour kind; OUTJSON holds one record a case.
"""
import json, os, subprocess, sys, time
from collections import Counter, defaultdict
from concurrent.futures import ThreadPoolExecutor

BIN = os.environ.get('DELONE_BIN', '/tmp/s19/delone_cur')
JOBS = int(os.environ.get('JOBS', '2'))

def run_one(m, outd):
    name = m['name']
    ply = os.path.join(outd, name + '.ply'); st = os.path.join(outd, name + '.json')
    for f in (ply, st):
        if os.path.exists(f):
            os.remove(f)
    t0 = time.time()
    p = subprocess.run(['timeout', '120', BIN, 'reconstruct', m['path'], '-q', '-o', ply,
                        '--stats', st], capture_output=True, text=True)
    r = dict(name=name, path=m['path'], rc=p.returncode, secs=round(time.time() - t0, 3),
             err=p.stderr[-3000:], err1=(p.stderr.strip().splitlines() or [''])[0],
             exp=m.get('exp'), shells_true=m.get('shells'))
    for k in ('shape', 'kind', 'orient', 'px_across', 'dz_px', 'levels', 'contours', 'points',
              'isolated_islands', 'touching_islands'):
        r[k] = m.get(k)
    if os.path.exists(st):
        try:
            s = json.load(open(st))
            r['shells'] = [[sh['genus'], sh['volume']] for sh in s.get('shells', [])]
            rep = s.get('repairs') or {}
            r['forced_places'] = rep.get('forced_places')
            r['repairs'] = rep
            r['cross_sections'] = s.get('cross_sections')
            r['method'] = s.get('method')
            r['stats_seconds'] = (s.get('seconds') or {}).get('total')
        except Exception as e:
            r['stats_err'] = str(e)
    if p.returncode == 0 and os.path.exists(ply):
        c = subprocess.run(['timeout', '300', BIN, 'check', ply, '--json'], capture_output=True, text=True)
        r['check_rc'] = c.returncode
        try:
            cj = json.loads(c.stdout)
            r['check_ok'] = cj.get('ok')
            r['comps'] = [[co['genus'], co['signed_volume']] for co in cj.get('components', [])]
            if not cj.get('ok'):
                r['check_report'] = {k: (v if not isinstance(v, list) else len(v)) for k, v in cj.items()
                                     if k != 'components'}
        except Exception:
            r['check_ok'] = None
            r['check_err'] = (c.stdout[-500:] + c.stderr[-500:])
    return r

def key(sh):
    return sorted((int(g), bool(v < 0)) for g, v in sh)

def detail(exp, got):
    """how the shells differ: total genus, number of solid shells, number of cavities."""
    d = []
    for what, f in (('genus', lambda l: sum(g for g, c in l)),
                    ('shells', lambda l: sum(1 for g, c in l if not c)),
                    ('cavities', lambda l: sum(1 for g, c in l if c))):
        a, b = f(exp), f(got)
        if a != b:
            d.append(f"{what}{'+' if b > a else '-'}{abs(b - a)}")
    return ' '.join(d) or 'genus per shell'

def judge(r):
    fails = []
    err = r['err']
    if 'panicked' in err:
        fails.append('panic')
    if r['rc'] == 124:
        fails.append('timeout')
    elif r['rc'] != 0 and 'panicked' not in err:
        fails.append('refused')
    if r['rc'] == 0:
        if r.get('check_rc') != 0 or not r.get('check_ok'):
            fails.append('check')
        if r['exp'] is not None:
            exp = sorted((int(g), bool(c)) for g, c in r['exp'])
            got = got0 = key(r.get('shells') or [])
            # islands touching an adjacent level in projection may be capped apart or joined
            for _ in range(r.get('touching_islands') or 0):
                if got != exp and (0, False) in got and len(got) > len(exp):
                    got = list(got); got.remove((0, False))
            if got != exp:
                fails.append('topology')
                r['topology_detail'] = detail(exp, got)
            if 'comps' in r and key(r['comps']) != got0:
                fails.append('stats!=check')
    return fails

def got_str(r):
    sh = r.get('shells')
    if sh is None:
        return '-'
    return ' '.join(f"g{g}{'c' if v < 0 else ''}" for g, v in key(sh))

def main():
    man = json.load(open(sys.argv[1]))
    outj = sys.argv[2]
    filt = sys.argv[3] if len(sys.argv) > 3 else ''
    man = [m for m in man if filt in m['name']]
    outd = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), 'out')
    os.makedirs(outd, exist_ok=True)
    t0 = time.time()
    res = []
    if os.environ.get('REJUDGE'):     # judge the records of OUTJSON again against MANIFEST
        old = json.load(open(outj)); wall = old['wall_seconds']
        byname = {m['name']: m for m in man}
        for r in old['results']:
            if r['name'] in byname:
                m = byname[r['name']]
                r['exp'] = m.get('exp'); r['touching_islands'] = m.get('touching_islands')
                r['isolated_islands'] = m.get('isolated_islands'); r.pop('topology_detail', None)
                r['fails'] = judge(r); r['got'] = got_str(r)
                res.append(r)
    else:
        with ThreadPoolExecutor(JOBS) as ex:
            for r in ex.map(lambda m: run_one(m, outd), man):
                r['fails'] = judge(r)
                r['got'] = got_str(r)
                res.append(r)
        wall = time.time() - t0
    json.dump(dict(wall_seconds=wall, binary=BIN, results=res), open(outj, 'w'), indent=0)
    nf = [r for r in res if r['fails']]
    print(f"{len(res)} cases ({sum(1 for r in res if r['exp'] is not None)} with expected topology), "
          f"{len(nf)} fail, wall {wall:.0f} s, sum of case times {sum(r['secs'] for r in res):.0f} s")
    print('failure kinds:', dict(Counter(f for r in res for f in r['fails'])))
    for field in ('shape', 'kind', 'orient', 'px_across', 'dz_px'):
        tab = defaultdict(Counter)
        for r in res:
            tab[r[field]]['n'] += 1
            for f in r['fails']:
                tab[r[field]][f] += 1
        print(f'by {field}:')
        for k in sorted(tab, key=str):
            print(f'  {k}: ' + ', '.join(f'{a}={b}' for a, b in sorted(tab[k].items())))
    print('topology failures by detail:', dict(Counter(r['topology_detail'] for r in res if 'topology_detail' in r)))
    print('cases with isolated one-pixel islands (each expected as a shell of its own):',
          sum(1 for r in res if r.get('isolated_islands')),
          '; of them with islands touching an adjacent level in projection (may be joined):',
          sum(1 for r in res if r.get('touching_islands')))
    print('forced places (sum):', sum(r.get('forced_places') or 0 for r in res),
          ' cases with forced places:', sum(1 for r in res if r.get('forced_places')),
          ' cases leaving the cross-sections:',
          sum(1 for r in res if r.get('cross_sections') and any(v for v in r['cross_sections'].values())))
    print('refusal / panic first lines:')
    for line, c in Counter(r['err1'][:160] for r in nf if r['rc'] != 0).most_common(20):
        print(f'  {c} x {line}')

if __name__ == '__main__':
    main()
