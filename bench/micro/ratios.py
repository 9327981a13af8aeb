#!/usr/bin/env python3
"""Every benchmark of one omnitraj-microbench run as a multiple of the yardstick measured in
the same run (yardstick/minco_s4_3col/100: GCOPTER's MINCO, s = 4, 3 columns, per piece).

    build/bin/omnitraj-microbench --benchmark_repetitions=3 --benchmark_out=run.json \\
        --benchmark_out_format=json
    python3 bench/micro/ratios.py run.json
"""
import json
import statistics
import sys

if len(sys.argv) != 2:
    sys.exit(__doc__)
with open(sys.argv[1]) as f:
    run = json.load(f)
per_piece = {}
for b in run["benchmarks"]:
    if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    if "ns_per_piece" not in b:
        continue
    name = b.get("run_name", b["name"])
    per_piece.setdefault(name, []).append(b["ns_per_piece"])
yard = "yardstick/minco_s4_3col/100"
if yard not in per_piece:
    sys.exit(f"ratios.py: {sys.argv[1]} has no {yard} (run it in the same invocation)")
g = statistics.median(per_piece[yard])
print(f"G = {g:.1f} ns per piece ({yard}, this run)")
print(f"{'benchmark':40} {'ns/piece':>10} {'x G':>8}")
for name, values in per_piece.items():
    v = statistics.median(values)
    print(f"{name:40} {v:10.1f} {v / g:8.2f}")
