#!/usr/bin/env python3
"""settings.threads on the paper bench: runs `omnitraj bench paper --threads 1` and
`--threads N` alternately (--rounds times each) on the same maps, checks that every map's
iterations and verdict are the same for both (the objective is bit-identical for any thread
count), and prints the median over maps of t_opt in each and their ratio.

    python3 bench/paper/threads.py build/bin/omnitraj [--threads 2] [--maps 20] [--rounds 3]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("omnitraj")
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--maps", type=int, default=20)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--rounds", type=int, default=3)
args = parser.parse_args()
if not os.access(args.omnitraj, os.X_OK):
    sys.exit(f"threads.py: {args.omnitraj} is not an executable")

runs = {1: [], args.threads: []}
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run.jsonl")
    for r in range(args.rounds):
        for threads in runs:
            print(f"round {r + 1}/{args.rounds}: --threads {threads}", file=sys.stderr, flush=True)
            subprocess.run([args.omnitraj, "bench", "paper", "--maps", str(args.maps), "--seed",
                            str(args.seed), "--threads", str(threads), "-q", "--jsonl", out],
                           check=True, stdout=subprocess.DEVNULL)
            with open(out) as f:
                runs[threads].append({row["seed"]: row for row in map(json.loads, f)})

one, many = runs[1], runs[args.threads]
same = all(a[s]["iterations"] == b[s]["iterations"] and a[s]["verified"] == b[s]["verified"]
           and a[s]["duration"] == b[s]["duration"]
           for a in one for b in many for s in a)
print(f"iterations, verdicts and durations identical for 1 and {args.threads} threads: "
      f"{'yes' if same else 'NO'}")
for key in ("t_opt_ms", "t_opt_per_piece_ms"):
    t1 = statistics.median(row[key] for run in one for row in run.values())
    tn = statistics.median(row[key] for run in many for row in run.values())
    print(f"{key:20} 1 thread {t1:8.3f}   {args.threads} threads {tn:8.3f}   speed-up {t1 / tn:.3f}")
per_map = [statistics.median(run[s]["t_opt_ms"] for run in one) /
           statistics.median(run[s]["t_opt_ms"] for run in many) for s in one[0]]
print(f"speed-up per map (median of rounds): min {min(per_map):.3f}, median "
      f"{statistics.median(per_map):.3f}, max {max(per_map):.3f}")
sys.exit(0 if same else 1)
