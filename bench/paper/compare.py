#!/usr/bin/env python3
"""Two variants of the paper bench side by side: runs `A bench paper ARGS_A` and `B bench
paper ARGS_B` alternately (--rounds times each, so machine noise falls on both) on the same
maps and prints, per stage, the median over maps and rounds in A and B and B / A, the
verified counts, the per-map ratios of path length and t_opt, and whether every map's
iterations, verdict and flight duration agree.

Two builds:         compare.py OLD/bin/omnitraj build/bin/omnitraj [--maps 20] [--rounds 2]
Two thread counts:  compare.py build/bin/omnitraj build/bin/omnitraj --args-a=--threads=1 \\
                        --args-b=--threads=2 --rounds 5      (the results must agree)
"""
import argparse
import json
import os
import shlex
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
parser.add_argument("--args-a", default="", help="more `bench paper` arguments for A only")
parser.add_argument("--args-b", default="", help="more `bench paper` arguments for B only")
args = parser.parse_args()
for binary in (args.a, args.b):
    if not os.access(binary, os.X_OK):
        sys.exit(f"compare.py: {binary} is not an executable")

STAGES = ["t_grid_ms", "t_search_ms", "t_corridor_ms", "t_frontend_ms", "t_opt_ms",
          "t_opt_per_piece_ms", "cells_expanded", "path_length", "polytopes", "pieces",
          "iterations", "duration"]
variants = (("A", args.a, shlex.split(args.args_a)), ("B", args.b, shlex.split(args.args_b)))
runs = {"A": [], "B": []}  # per round: {seed: row}
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run.jsonl")
    for r in range(args.rounds):
        for name, binary, extra in variants:
            print(f"round {r + 1}/{args.rounds}: {name}", file=sys.stderr, flush=True)
            subprocess.run([binary, "bench", "paper", "--maps", str(args.maps), "--seed",
                            str(args.seed), "-q", "--jsonl", out, *extra],
                           check=True, stdout=subprocess.DEVNULL)
            with open(out) as f:
                runs[name].append({row["seed"]: row for row in map(json.loads, f)})


def rows(name):
    return [row for run in runs[name] for row in run.values()]


def median(name, key):
    values = [row[key] for row in rows(name) if key in row]
    return statistics.median(values) if values else float("nan")


def per_map(name, key):  # seed -> median over rounds
    return {s: statistics.median(run[s][key] for run in runs[name]) for s in runs[name][0]}


print(f"{'median over maps':22} {'A':>10} {'B':>10} {'B / A':>7}")
for key in STAGES:
    a, b = median("A", key), median("B", key)
    print(f"{key:22} {a:10.3f} {b:10.3f} {b / a if a else float('nan'):7.3f}")
# The front end against the optimisation in the same run (issue 12's "no longer than").
for name in ("A", "B"):
    share = [(row["t_frontend_ms"] + row["t_corridor_ms"]) / row["t_opt_ms"] for row in rows(name)]
    print(f"{name}: (front end + corridor) / optimisation, median of maps "
          f"{statistics.median(share):.3f}; verified "
          f"{sum(bool(row.get('verified')) for row in rows(name))} of {len(rows(name))}")
for key, label in (("path_length", "path length"), ("t_opt_ms", "t_opt")):
    a, b = per_map("A", key), per_map("B", key)
    ratios = sorted(b[s] / a[s] for s in a if a[s] and b.get(s))
    if ratios:
        print(f"{label} B / A per map: min {ratios[0]:.4f}, median "
              f"{statistics.median(ratios):.4f}, max {ratios[-1]:.4f}; "
              f"{sum(r > 1 + 1e-9 for r in ratios)} of {len(ratios)} above 1")
same = sum(all(ra[s][k] == rb[s][k] for k in ("iterations", "verified", "duration"))
           for ra in runs["A"] for rb in runs["B"] for s in ra)
total = sum(len(ra) for ra in runs["A"]) * len(runs["B"])
print(f"iterations, verdict and duration identical in A and B: {same} of {total} pairs")
print(f"A = {args.a} {args.args_a}\nB = {args.b} {args.args_b}\n"
      f"{args.rounds} alternating rounds of {args.maps} maps each")
