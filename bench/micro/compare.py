#!/usr/bin/env python3
"""Two omnitraj-microbench builds side by side: runs A and B alternately (--rounds times each,
so machine noise falls on both) and prints each benchmark's ns per piece in both and B / A.
For flags that change everything, the yardstick included (OMNITRAJ_NATIVE): a ratio to the
yardstick would hide them. --stat min takes each side's fastest round instead of the median:
on a loaded machine the load only ever adds time, so the minimum moves least (check that the
yardstick's B / A stays near 1 either way).

    python3 bench/micro/compare.py build/bin/omnitraj-microbench \\
        build-native/bin/omnitraj-microbench [--rounds 3] [--filter REGEX] [--stat min]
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
parser.add_argument("--rounds", type=int, default=3)
parser.add_argument("--filter", default="yardstick|minco/4/100$|objective/.*/100$")
parser.add_argument("--stat", choices=("median", "min"), default="median",
                    help="each side's median (default) or fastest round")
args = parser.parse_args()
for binary in (args.a, args.b):
    if not os.access(binary, os.X_OK):
        sys.exit(f"compare.py: {binary} is not an executable")

results = {args.a: {}, args.b: {}}
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run.json")
    for _ in range(args.rounds):
        for binary in (args.a, args.b):
            subprocess.run([binary, f"--benchmark_filter={args.filter}",
                            f"--benchmark_out={out}", "--benchmark_out_format=json"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            for b in json.load(open(out))["benchmarks"]:
                if "ns_per_piece" in b:
                    results[binary].setdefault(b["name"], []).append(b["ns_per_piece"])
print(f"{'benchmark':36} {'A ns/piece':>11} {'B ns/piece':>11} {'B / A':>7}")
stat = statistics.median if args.stat == "median" else min
for name, values in results[args.a].items():
    a = stat(values)
    b = stat(results[args.b].get(name, [float("nan")]))
    print(f"{name:36} {a:11.1f} {b:11.1f} {b / a:7.3f}")
label = "medians" if args.stat == "median" else "fastest rounds"
print(f"A = {args.a}\nB = {args.b}\n{args.rounds} alternating runs each, {label}")
