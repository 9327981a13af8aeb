#!/usr/bin/env python3
"""A plan from Python against the same plan by `omnitraj plan`: the solver's own solve time
(solve_time_ms) of each, alternating, on the examples and a few hard-suite problems; prints the
median ratio Python / CLI per problem (the target: at most 1.05) and the wall time of each way.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/python_vs_cli.py [build/bin/omnitraj] [--repeats N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import omnitraj

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("binary", nargs="?", default=os.path.join(root, "build", "bin", "omnitraj"))
parser.add_argument("--repeats", type=int, default=7)
args = parser.parse_args()
if not os.access(args.binary, os.X_OK):
    sys.exit(f"python_vs_cli.py: {args.binary} is not an executable (build omnitraj_cli)")

with tempfile.TemporaryDirectory() as tmp:
    suite = os.path.join(tmp, "suite")
    subprocess.run([args.binary, "suite", "--out", suite, "--family", "slot,walls", "--count", "4",
                    "-q"], check=True)
    problems = [os.path.join(root, "examples", f) for f in sorted(os.listdir(os.path.join(root, "examples")))
                if f.endswith(".json")]
    problems += [os.path.join(suite, f) for f in sorted(os.listdir(suite))]
    print(f"{'problem':32} {'CLI ms':>9} {'Python ms':>10} {'ratio':>7} {'CLI wall':>9} {'Py wall':>8}")
    ratios = []
    for path in problems:
        cli_ms, py_ms, cli_wall, py_wall = [], [], [], []
        out = os.path.join(tmp, "t.json")
        for _ in range(args.repeats):
            t0 = time.monotonic()
            subprocess.run([args.binary, "plan", path, "-o", out, "-q"], check=False)
            cli_wall.append(time.monotonic() - t0)
            cli_ms.append(json.load(open(out))["solve_time_ms"])
            t0 = time.monotonic()
            r = omnitraj.plan(omnitraj.Problem.from_file(path))
            py_wall.append(time.monotonic() - t0)
            py_ms.append(r.solve_time_ms)
        c, p = statistics.median(cli_ms), statistics.median(py_ms)
        ratios.append(p / c)
        print(f"{os.path.basename(path)[:32]:32} {c:9.2f} {p:10.2f} {p / c:7.3f} "
              f"{1e3 * statistics.median(cli_wall):8.1f}ms {1e3 * statistics.median(py_wall):7.1f}ms")
    print(f"median ratio Python / CLI solve time: {statistics.median(ratios):.3f} "
          f"(max {max(ratios):.3f}) over {len(ratios)} problems, {args.repeats} alternating runs each")
