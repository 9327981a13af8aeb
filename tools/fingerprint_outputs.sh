#!/usr/bin/env bash
# Plans every example (examples/ = the built-in scenarios) with each attitude map and several
# solvers, plus the demo's map pipeline, and prints one hash per trajectory file with the
# timings taken out. Run it with two builds to show that a refactor changed no result:
#   bash tools/fingerprint_outputs.sh OLD/build/bin/omnitraj > old.txt
#   bash tools/fingerprint_outputs.sh build/bin/omnitraj > new.txt && diff old.txt new.txt
set -euo pipefail
bin=${1:?usage: fingerprint_outputs.sh PATH/TO/omnitraj}
root="$(cd "$(dirname "$0")/.." && pwd)"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
strip() {  # the file without its timings (keys ending in _ms, and "t_*" of bench paper)
  python3 -c '
import json, sys, hashlib
def clean(v):
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()
                if not (k.endswith("_ms") or k in ("time_ms", "elapsed_s", "round_times_ms"))}
    if isinstance(v, list):
        return [clean(x) for x in v]
    return v
d = clean(json.load(open(sys.argv[1])))
print(hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16])' "$1"
}
for f in "$root"/examples/*.json; do
  name=$(basename "$f" .json)
  for map in stereographic euler_zyx lie_algebra; do
    "$bin" plan "$f" -o "$out/t.json" --attitude-map "$map" >/dev/null 2>&1 || true
    echo "$name $map lbfgs $(strip "$out/t.json")"
  done
  for solver in nlopt_lbfgs ceres_lbfgs; do
    "$bin" plan "$f" -o "$out/t.json" --solver "$solver" >/dev/null 2>&1 || true
    echo "$name stereographic $solver $(strip "$out/t.json")"
  done
done
# The constrained backends stop at their time limit here: a few iterations and no time limit
# make them deterministic.
python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
d["settings"].update({"max_iterations": 4, "time_limit": 1e6, "samples_per_piece": 8})
json.dump(d, open(sys.argv[2], "w"))' "$root/examples/slot.json" "$out/slot_short.json"
for solver in nlopt_slsqp_constrained ipopt_constrained; do
  "$bin" plan "$out/slot_short.json" -o "$out/t.json" --solver "$solver" >/dev/null 2>&1 || true
  echo "slot_short stereographic $solver $(strip "$out/t.json")"
done
"$bin" demo --out "$out/demo" --no-figures >/dev/null 2>&1 || true
for f in problem trajectory; do echo "demo $f $(strip "$out/demo/$f.json")"; done
