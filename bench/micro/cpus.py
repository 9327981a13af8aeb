#!/usr/bin/env python3
"""Each CPU's speed on the same 1-thread benchmarks, pinned to it in turn: run it before
measuring a speed-up with threads. On a shared virtual machine one vCPU can give much less
than another (it may share its core's execution units with a load outside the guest), and
then no thread count can reach the ratio that equal CPUs would give; the serial parts also
run at the speed of whichever CPU the calling thread is on.

    python3 bench/micro/cpus.py build/bin/omnitraj-microbench [--rounds 3] [--filter REGEX]

Prints, per benchmark and CPU, the fastest round's ns per piece and its speed relative to
the fastest CPU (1.00 = as fast), then the sum of those speeds: about the number of CPUs'
worth of throughput the machine has now (the bound for a speed-up before any serial part).
Linux only (sched_setaffinity).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("binary")
parser.add_argument("--rounds", type=int, default=3)
parser.add_argument("--filter", default="yardstick|objective_threads/1/1/")
args = parser.parse_args()
if not os.access(args.binary, os.X_OK):
    sys.exit(f"cpus.py: {args.binary} is not an executable")
if not hasattr(os, "sched_setaffinity"):
    sys.exit("cpus.py: this system cannot pin a process to a CPU (no sched_setaffinity)")
if args.rounds < 1:
    sys.exit("cpus.py: --rounds must be at least 1")

cpus = sorted(os.sched_getaffinity(0))
if len(cpus) < 2:
    print(f"cpus.py: this process may run on one CPU only ({cpus}); nothing to compare")
    sys.exit(0)

best = {}  # (benchmark, cpu) -> fastest ns per piece
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "run.json")
    for r in range(args.rounds):
        for cpu in cpus:  # the CPUs alternate, so that a change of load falls on all of them
            print(f"round {r + 1}/{args.rounds}, CPU {cpu} ...", file=sys.stderr, flush=True)
            if os.path.exists(out):
                os.remove(out)  # never read the previous run's results as this one's
            subprocess.run([args.binary, f"--benchmark_filter={args.filter}",
                            f"--benchmark_out={out}", "--benchmark_out_format=json"],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           preexec_fn=lambda c=cpu: os.sched_setaffinity(0, {c}))
            try:
                with open(out) as f:
                    runs = [b for b in json.load(f)["benchmarks"]
                            if b.get("run_type", "iteration") == "iteration"]
            except (OSError, ValueError, KeyError):  # no output: nothing matched the filter
                runs = []
            if not runs:
                sys.exit(f"cpus.py: no benchmark matches --filter={args.filter}")
            for b in runs:
                ns = b.get("ns_per_piece", b["real_time"])
                key = (b["name"], cpu)
                best[key] = min(best.get(key, float("inf")), ns)

names = sorted({name for name, _ in best})
width = max(len(n) for n in names)
print(f"{'benchmark':<{width}}  " + "  ".join(f"{'CPU ' + str(c):>16}" for c in cpus)
      + "  sum of speeds")
for name in names:
    fastest = min(best[(name, c)] for c in cpus)
    speeds = [fastest / best[(name, c)] for c in cpus]
    cells = "  ".join(f"{best[(name, c)]:>9.1f} ({s:.2f})" for c, s in zip(cpus, speeds))
    print(f"{name:<{width}}  {cells}  {sum(speeds):.2f}")
