#!/usr/bin/env bash
# export_px4_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR
#
# `omnitraj export --format px4-csv` and `--format mavlink`, each read back by an independent
# reader and compared with the trajectory's samples as tests/tools/export_reference computes
# them (without flight/): the CSV by Python's csv module (tests/python/read_px4_csv.py, to
# 1e-9), the .tlog by node-mavlink (tests/js/read_mavlink_tlog.mjs: CRCs, seq, type masks,
# stamps, every float32 field). Then the refusals: MAVLink in ENU, no maximum thrust, a thrust
# above it; each exits 2 with one line and leaves the target as it was.
set -euo pipefail
omnitraj=${1:?usage: export_px4_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
reference=${2:?usage: export_px4_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
src=${3:?usage: export_px4_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
work=${4:?usage: export_px4_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
fail() { echo "FAIL: $*" >&2; exit 1; }

python=/usr/bin/python3
[ -x "$python" ] || fail "no $python"
command -v node >/dev/null || fail "no node on PATH (the MAVLink reader runs under node)"
[ -d "$src/tests/js/node_modules/node-mavlink" ] ||
  fail "node-mavlink is not installed: run 'npm ci' in $src/tests/js"

rm -rf "$work"
mkdir -p "$work"
rate=50
max_thrust=60
start_time=1700000000.25  # the .tlog stamps: seconds since the Unix epoch of t = 0

for name in slot slot_tilt_rotor; do
  problem="$src/examples/$name.json"
  traj="$work/$name.traj.json"
  "$omnitraj" plan "$problem" -o "$traj" > "$work/$name.plan.log" 2>&1 ||
    fail "planning $name: $(tail -3 "$work/$name.plan.log")"
  "$reference" "$problem" "$traj" $rate ned "$work/$name.ned.json" || fail "reference of $name"

  "$omnitraj" export "$traj" --problem "$problem" --format px4-csv -o "$work/$name.csv" \
    --rate $rate --frame ned --max-thrust $max_thrust || fail "px4-csv export of $name"
  "$python" "$src/tests/python/read_px4_csv.py" "$work/$name.csv" "$work/$name.ned.json" \
    $max_thrust || fail "the px4-csv export of $name does not read back"

  "$omnitraj" export "$traj" --problem "$problem" --format mavlink -o "$work/$name.tlog" \
    --rate $rate --frame ned --max-thrust $max_thrust --start-time $start_time ||
    fail "mavlink export of $name"
  node "$src/tests/js/read_mavlink_tlog.mjs" "$work/$name.tlog" "$work/$name.ned.json" \
    $max_thrust $start_time || fail "the mavlink export of $name does not read back"
done

# The CSV takes either frame: in ENU/FLU it holds the reference's ENU values.
name=slot_tilt_rotor
"$reference" "$src/examples/$name.json" "$work/$name.traj.json" $rate enu "$work/$name.enu.json" ||
  fail "ENU reference"
"$omnitraj" export "$work/$name.traj.json" --problem "$src/examples/$name.json" \
  --format px4-csv -o "$work/$name.enu.csv" --rate $rate --frame enu --max-thrust $max_thrust ||
  fail "px4-csv export in enu"
"$python" "$src/tests/python/read_px4_csv.py" "$work/$name.enu.csv" "$work/$name.enu.json" \
  $max_thrust || fail "the ENU px4-csv export does not read back"

# Refusals: exit 2, one line naming the cause, no file written, an existing one kept.
refuses() {  # refuses WHAT PATTERN OUT ARGS...
  local what=$1 pattern=$2 out=$3 rc=0
  shift 3
  "$omnitraj" export "$@" -o "$out" > "$work/out.txt" 2> "$work/err.txt" || rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, not 2 ($(cat "$work/err.txt"))"
  [ "$(wc -l < "$work/err.txt")" -eq 1 ] || fail "$what: not one line: $(cat "$work/err.txt")"
  grep -q -- "$pattern" "$work/err.txt" || fail "$what: no '$pattern' in: $(cat "$work/err.txt")"
}
traj="$work/slot.traj.json"
problem="$src/examples/slot.json"
refuses "mavlink in enu" "--frame ned" "$work/enu.tlog" "$traj" --problem "$problem" \
  --format mavlink --rate $rate --frame enu --max-thrust $max_thrust
[ ! -e "$work/enu.tlog" ] || fail "mavlink in enu wrote $work/enu.tlog"

# slot.json's vehicle has no rotors: without --max-thrust nothing normalises the thrust.
refuses "px4-csv without a maximum thrust" "needs the maximum thrust" "$work/none.csv" "$traj" \
  --problem "$problem" --format px4-csv --rate $rate --frame ned
[ ! -e "$work/none.csv" ] || fail "px4-csv without a maximum thrust wrote a file"
refuses "mavlink without a maximum thrust" "needs the maximum thrust" "$work/none.tlog" \
  "$traj" --problem "$problem" --format mavlink --rate $rate --frame ned
[ ! -e "$work/none.tlog" ] || fail "mavlink without a maximum thrust wrote a file"

# A hover needs m g = 19.6 N: a maximum of 10 N would need normalised thrust beyond 1.
for format in px4-csv mavlink; do
  out="$work/kept.$format"
  echo keep > "$out"
  refuses "$format above the maximum thrust" "more than the maximum thrust 10 N" "$out" \
    "$traj" --problem "$problem" --format $format --rate $rate --frame ned --max-thrust 10
  [ "$(cat "$out")" = keep ] || fail "$format above the maximum thrust changed $out"
done

if ls -A "$work" | grep -q '\.tmp-'; then fail "a temporary file was left in $work"; fi

echo "export_px4_test: px4-csv and mavlink exports of slot and slot_tilt_rotor read back"
