#!/usr/bin/env python3
"""An attitude-map ablation from Python: every problem (the examples and a few hard-suite
passages) planned with each attitude map; a table of verified runs, solve time and cost per
map, and a figure of the solve times (needs matplotlib: Debian's python3-matplotlib).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/ablation.py [--out DIR] [--suite N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import omnitraj

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "..", "..")
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="ablation", help="folder for ablation.png and rows.jsonl")
parser.add_argument("--suite", type=int, default=5,
                    help="hard-suite problems to add (omnitraj suite --count), 0 for none")
parser.add_argument("--binary", default=os.path.join(root, "build", "bin", "omnitraj"),
                    help="the omnitraj program, to write the suite")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

problems = {}
examples = os.path.join(root, "examples")
for f in sorted(os.listdir(examples)):
    if f.endswith(".json"):
        problems[f[:-5]] = omnitraj.Problem.from_file(os.path.join(examples, f))
with tempfile.TemporaryDirectory() as tmp:
    if args.suite > 0:
        subprocess.run([args.binary, "suite", "--out", tmp, "--count", str(args.suite), "-q"],
                       check=True)
        for f in sorted(os.listdir(tmp)):
            problems[f[:-5]] = omnitraj.Problem.from_file(os.path.join(tmp, f))

maps = [m["name"] for m in omnitraj.attitude_maps()]
rows = []
for name, problem in problems.items():
    for m in maps:
        r = omnitraj.plan(problem, attitude_map=m)
        rows.append({"problem": name, "attitude_map": m, "verified": r.verified,
                     "solve_time_ms": r.solve_time_ms, "iterations": r.iterations,
                     "cost": r.cost["total"]})

print(f"{len(problems)} problems x {len(maps)} attitude maps")
print(f"{'attitude map':14} {'verified':>9} {'median ms':>10} {'median iterations':>18}")
for m in maps:
    mine = [r for r in rows if r["attitude_map"] == m]
    print(f"{m:14} {sum(r['verified'] for r in mine):4}/{len(mine):<4} "
          f"{statistics.median(r['solve_time_ms'] for r in mine):10.2f} "
          f"{statistics.median(r['iterations'] for r in mine):18.0f}")
with open(os.path.join(args.out, "rows.jsonl"), "w") as f:
    for r in rows:
        f.write(json.dumps(r) + "\n")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("ablation.py: no figure: this interpreter lacks matplotlib (Debian: "
          "python3-matplotlib, with /usr/bin/python3)", file=sys.stderr)
    sys.exit(0)
names = list(problems)
fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(names)), 4))
width = 0.8 / len(maps)
for k, m in enumerate(maps):
    ms = [next(r["solve_time_ms"] for r in rows if r["problem"] == n and r["attitude_map"] == m)
          for n in names]
    ax.bar([i + k * width for i in range(len(names))], ms, width, label=m)
ax.set_xticks([i + 0.4 - width / 2 for i in range(len(names))])
ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
ax.set_ylabel("solve time, ms")
ax.set_yscale("log")
ax.set_title("attitude-map ablation")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(args.out, "ablation.png"), dpi=120)
print("wrote", os.path.join(args.out, "ablation.png"))
