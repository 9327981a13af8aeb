#!/usr/bin/env python3
"""Plan time of two builds side by side: Planner construction + plan() (feasibility loop,
dense check and, where the build has it, the certificate), alternating per case, on the
problems of `omnitraj suite` (each with the three attitude maps) and on the corridors of the
`bench paper` maps.

  python3 bench/ab/plan_time_ab.py OLD_TREE NEW_TREE [--work DIR] [--new-has-certificate]

Each TREE is a source tree with its Release build in TREE/build. The probe
(plan_time_probe.cpp) is compiled against each build's library. Prints a line per case and
the summary: verified by each, verified and certified by the new one, and the median of the
per-case time ratios new/old.
"""
import argparse, glob, json, os, statistics, subprocess, sys

p = argparse.ArgumentParser()
p.add_argument('old'); p.add_argument('new')
p.add_argument('--work', default='/tmp/omnitraj_ab')
p.add_argument('--new-has-certificate', action='store_true')
a = p.parse_args()
os.makedirs(a.work, exist_ok=True)
probe = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'plan_time_probe.cpp')

def build(tree, name, certificate):
    out = os.path.join(a.work, name)
    lib = os.path.join(tree, 'build', 'lib')
    cmd = ['g++', '-O2', '-std=c++20', '-I' + tree, '-I' + os.path.join(tree, 'build', 'generated'),
           '-I/usr/include/eigen3', probe, '-o', out, '-L' + lib, '-lomnitraj', '-lfmt',
           '-Wl,-rpath,' + lib] + (['-DOMNITRAJ_PROBE_CERTIFICATE'] if certificate else [])
    subprocess.run(cmd, check=True)
    return out

old = subprocess.Popen([build(a.old, 'probe_old', False)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
new = subprocess.Popen([build(a.new, 'probe_new', a.new_has_certificate)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
cli = os.path.join(a.new, 'build', 'bin', 'omnitraj')
suite = os.path.join(a.work, 'suite')
if not os.path.isdir(suite):
    subprocess.run([cli, 'suite', '--out', suite, '-q'], check=True)
for s in range(1, 21):
    problem = os.path.join(a.work, f'paper{s:02d}.json')
    if not os.path.exists(problem):
        m = os.path.join(a.work, f'map{s:02d}.json')
        subprocess.run([cli, 'map', '--seed', str(s), '-o', m], check=True, stdout=subprocess.DEVNULL)
        subprocess.run([cli, 'corridor', m, '-o', problem], check=True, stdout=subprocess.DEVNULL)
cases = [(f, m) for f in sorted(glob.glob(os.path.join(suite, '*.json')))
         for m in ('stereographic', 'euler_zyx', 'lie_algebra')]
cases += [(f, 'stereographic') for f in sorted(glob.glob(os.path.join(a.work, 'paper*.json')))]

def ask(proc, f, m):
    proc.stdin.write(f'{f} {m}\n'); proc.stdin.flush()
    x = proc.stdout.readline().split()
    return float(x[2]), x[3] == '1', x[4] == '1', x[5] == '1'

rows = []
for k, (f, m) in enumerate(cases):
    order = [('old', old), ('new', new)]
    if k % 2: order.reverse()
    res = {name: ask(proc, f, m) for name, proc in order}
    rows.append(dict(set='paper' if os.path.basename(f).startswith('paper') else 'suite',
                     problem=os.path.basename(f), map=m, ms_old=res['old'][0], ms_new=res['new'][0],
                     verified_old=res['old'][1], verified_new=res['new'][1],
                     certified=res['new'][2], refined=res['new'][3]))
    print(json.dumps(rows[-1]), flush=True)
for name in ('suite', 'paper'):
    R = [r for r in rows if r['set'] == name]
    print(f"{name}: {len(R)} runs; verified old {sum(r['verified_old'] for r in R)}, new "
          f"{sum(r['verified_new'] for r in R)} (verified and certified {sum(r['verified_new'] and r['certified'] for r in R)}); "
          f"verified by old only {sum(r['verified_old'] and not r['verified_new'] for r in R)}; "
          f"refined {sum(r['refined'] for r in R)}; plan time new/old: median ratio "
          f"{statistics.median([r['ms_new'] / r['ms_old'] for r in R]):.3f} (median "
          f"{statistics.median([r['ms_old'] for r in R]):.2f} against {statistics.median([r['ms_new'] for r in R]):.2f} ms)")
