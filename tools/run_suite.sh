#!/usr/bin/env bash
# Generates the hard-but-feasible suite (`omnitraj suite`, docs/suite.md) and plans every
# problem with each attitude map (`omnitraj plan P -o T --attitude-map M`; exit 0 = verified),
# then prints verified/total by family and map with the median plan time (the solver's
# solve_time_ms of every run, verified or not) and the median wall time of the command.
#
#   bash tools/run_suite.sh [PATH/TO/omnitraj] [OUT_DIR]
#   env: SEED (1), COUNT (60), FAMILY (all), MAPS (stereographic,euler_zyx,lie_algebra),
#        SOLVER (lbfgs), JOBS (1: runs in parallel; timings are cleanest with 1),
#        SET (settings overrides KEY=VALUE[,KEY=VALUE...], VALUE as JSON, written into copies
#        of the problem files, e.g. SET=feasibility_rounds=0 for the feasibility loop off)
# OUT_DIR (default: a temporary folder, removed at the end) keeps problems/, trajectories/ and
# results.csv (one row per run; "rounds" is the feasibility loop's, 1 when it did not re-solve).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin=${1:-$root/build/bin/omnitraj}
[ -x "$bin" ] || { echo "run_suite.sh: $bin is not an executable (build omnitraj_cli)" >&2; exit 2; }
if [ -n "${2:-}" ]; then
  out=$2
  mkdir -p "$out"
else
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi
"$bin" suite --out "$out/problems" --seed "${SEED:-1}" --count "${COUNT:-60}" \
  --family "${FAMILY:-all}" -q
mkdir -p "$out/trajectories"
python3 - "$bin" "$out" "${MAPS:-stereographic,euler_zyx,lie_algebra}" "${SOLVER:-lbfgs}" \
  "${JOBS:-1}" "${SET:-}" <<'EOF'
import concurrent.futures, csv, json, os, statistics, subprocess, sys, time

binary, out, maps, solver, jobs = sys.argv[1], sys.argv[2], sys.argv[3].split(","), sys.argv[4], int(sys.argv[5])
problems = sorted(f for f in os.listdir(os.path.join(out, "problems")) if f.endswith(".json"))
problem_dir = os.path.join(out, "problems")
if sys.argv[6]:
    overrides = {}
    for item in sys.argv[6].split(","):
        key, _, value = item.partition("=")
        try:
            overrides[key] = json.loads(value)
        except ValueError:
            sys.exit(f"run_suite.sh: SET: {item!r} is not KEY=JSON_VALUE")
    problem_dir = os.path.join(out, "problems_set")
    os.makedirs(problem_dir, exist_ok=True)
    for name in problems:
        with open(os.path.join(out, "problems", name)) as f:
            doc = json.load(f)
        doc.setdefault("settings", {}).update(overrides)
        with open(os.path.join(problem_dir, name), "w") as f:
            json.dump(doc, f)

def run(task):
    name, amap = task
    problem = os.path.join(problem_dir, name)
    traj = os.path.join(out, "trajectories", f"{name[:-5]}.{amap}.json")
    t0 = time.monotonic()
    r = subprocess.run([binary, "plan", problem, "-o", traj, "--attitude-map", amap,
                        "--solver", solver], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    wall = (time.monotonic() - t0) * 1e3
    status, solve_ms, rounds = "error", float("nan"), float("nan")
    if r.returncode in (0, 1) and os.path.exists(traj):
        with open(traj) as f:
            t = json.load(f)
        status, solve_ms = t.get("status", "?"), t.get("solve_time_ms") or float("nan")
        rounds = t.get("feasibility", {}).get("rounds", 1)
    return {"problem": name[:-5], "family": name.split("-")[0], "map": amap,
            "exit": r.returncode, "verified": r.returncode == 0, "status": status,
            "solve_ms": solve_ms, "wall_ms": wall, "rounds": rounds}

tasks = [(p, m) for p in problems for m in maps]
with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
    rows = list(pool.map(run, tasks))
with open(os.path.join(out, "results.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)

families = []
for r in rows:
    if r["family"] not in families:
        families.append(r["family"])

def median(values):
    values = [v for v in values if v == v]
    return statistics.median(values) if values else float("nan")

print(f"{'family':<14} {'map':<14} {'verified':>9} {'median plan ms':>15} {'median wall ms':>15}"
      f" {'median rounds':>14}")
for fam in families + ["all"]:
    for amap in maps:
        sel = [r for r in rows if (fam == "all" or r["family"] == fam) and r["map"] == amap]
        ok = sum(r["verified"] for r in sel)
        errors = sum(r["exit"] not in (0, 1) for r in sel)
        note = f"  ({errors} errors)" if errors else ""
        print(f"{fam:<14} {amap:<14} {f'{ok}/{len(sel)}':>9} {median(r['solve_ms'] for r in sel):>15.1f}"
              f" {median(r['wall_ms'] for r in sel):>15.1f} {median(r['rounds'] for r in sel):>14g}{note}")
EOF
