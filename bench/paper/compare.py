#!/usr/bin/env python3
"""Two omnitraj builds on the paper bench, side by side: runs `A bench paper` and `B bench
paper` alternately (--rounds times each, so machine noise falls on both) on the same maps and
prints, per stage, the median over maps and rounds in A and B and B / A, the verified counts,
and the per-map ratio of the path lengths (B / A: the front end's "no longer paths").

    python3 bench/paper/compare.py OLD/bin/omnitraj build/bin/omnitraj [--maps 20] [--rounds 2]
        [-- EXTRA BENCH PAPER ARGUMENTS]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("a")
parser.add_argument("b")
parser.add_argument("--maps", type=int, default=20)
parser.add_argument("--seed", type=int, default=1)
parser.add_argument("--rounds", type=int, default=2)
parser.add_argument("extra", nargs="*", help="passed to both `bench paper` runs")
args = parser.parse_args()
for binary in (args.a, args.b):
    if not os.access(binary, os.X_OK):
        sys.exit(f"compare.py: {binary} is not an executable")

STAGES = ["t_grid_ms", "t_search_ms", "t_corridor_ms", "t_frontend_ms", "t_opt_ms",
          "t_opt_per_piece_ms", "cells_expanded", "path_length", "polytopes", "pieces",
          "iterations", "duration"]
rows = {args.a: [], args.b: []}
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run.jsonl")
    for r in range(args.rounds):
        for binary in (args.a, args.b):
            print(f"round {r + 1}/{args.rounds}: {binary}", file=sys.stderr, flush=True)
            subprocess.run([binary, "bench", "paper", "--maps", str(args.maps), "--seed",
                            str(args.seed), "-q", "--jsonl", out, *args.extra],
                           check=True, stdout=subprocess.DEVNULL)
            with open(out) as f:
                rows[binary] += [json.loads(line) for line in f]


def median(binary, key):
    values = [row[key] for row in rows[binary] if key in row]
    return statistics.median(values) if values else float("nan")


print(f"{'median over maps':22} {'A':>10} {'B':>10} {'B / A':>7}")
for key in STAGES:
    a, b = median(args.a, key), median(args.b, key)
    print(f"{key:22} {a:10.3f} {b:10.3f} {b / a if a else float('nan'):7.3f}")
# The front end against the optimisation in the same run (the "no longer than").
for binary, name in ((args.a, "A"), (args.b, "B")):
    ratio = [row["t_frontend_ms"] + row["t_corridor_ms"] for row in rows[binary]]
    opt = [row["t_opt_ms"] for row in rows[binary]]
    print(f"{name}: (front end + corridor) / optimisation, median of maps "
          f"{statistics.median([f / o for f, o in zip(ratio, opt)]):.3f}; verified "
          f"{sum(bool(row.get('verified')) for row in rows[binary])} of {len(rows[binary])}")
length = {args.a: {}, args.b: {}}
for binary in (args.a, args.b):
    for row in rows[binary]:
        length[binary][row["seed"]] = row.get("path_length")
ratios = sorted(length[args.b][s] / length[args.a][s] for s in length[args.a]
                if length[args.a][s] and length[args.b].get(s))
if ratios:
    print(f"path length B / A per map: min {ratios[0]:.4f}, median "
          f"{statistics.median(ratios):.4f}, max {ratios[-1]:.4f}; "
          f"{sum(r > 1 + 1e-9 for r in ratios)} of {len(ratios)} longer")
print(f"A = {args.a}\nB = {args.b}\n{args.rounds} alternating rounds of {args.maps} maps each")
