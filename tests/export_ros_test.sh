#!/usr/bin/env bash
# The ROS exports read back by independent readers: for examples/slot.json (no rotors) and
# examples/slot_tilt_rotor.json (tilt-rotors), in ENU and NED, `omnitraj export --format rosbag`
# is read by ROS 1's Python rosbag (tests/python/read_rosbag.py) and `--format mcap` by
# Foxglove's @mcap/core + rosmsg2-serialization (tests/js/read_mcap.mjs); both compare every
# value with tests/tools/export_reference to 1e-9. Also: absolute stamps (--start-time), the same
# bytes from two runs, no temporary file left. Then the readers must refuse: a bag or an MCAP
# file checked against the other frame's values, and an MCAP file with one byte changed.
#
# usage: export_ros_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR
# Fails with a message naming what is missing when node, tests/js/node_modules or /usr/bin/python3
# with rosbag is missing (tools/test.sh installs them).
set -euo pipefail
omnitraj=${1:?usage: export_ros_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
reference=${2:?usage: export_ros_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
src=${3:?usage: export_ros_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
work=${4:?usage: export_ros_test.sh OMNITRAJ EXPORT_REFERENCE SOURCE_DIR WORK_DIR}
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "export_ros_test: cannot run: $* (bash tools/test.sh installs it)" >&2; exit 1; }

python=/usr/bin/python3  # Debian's, with python3-rosbag (a python3 on PATH may lack it)
"$python" -c 'import rosbag' 2>/dev/null || skip "$python cannot import rosbag (python3-rosbag)"
command -v node >/dev/null || skip "no node (nodejs) on PATH"
[ -d "$src/tests/js/node_modules/@mcap/core" ] ||
  skip "no $src/tests/js/node_modules (npm ci --prefix $src/tests/js)"
read_rosbag() { "$python" "$src/tests/python/read_rosbag.py" "$@"; }
read_mcap() { node "$src/tests/js/read_mcap.mjs" "$@"; }

rm -rf "$work"
mkdir -p "$work/tmp"
# librosbag writes into the temporary directory first: it must be left empty.
export TMPDIR="$work/tmp"

for name in slot slot_tilt_rotor; do
  problem="$src/examples/$name.json"
  traj="$work/$name.traj.json"
  "$omnitraj" plan "$problem" -o "$traj" >/dev/null || fail "omnitraj plan $name"
  for frame in enu ned; do
    base="$work/$name.$frame"
    "$reference" "$problem" "$traj" 50 "$frame" "$base.ref.json" || fail "export_reference $name $frame"
    "$omnitraj" export "$traj" --problem "$problem" --format rosbag -o "$base.bag" --rate 50 \
      --frame "$frame" >/dev/null || fail "omnitraj export --format rosbag ($name, $frame)"
    "$omnitraj" export "$traj" --problem "$problem" --format mcap -o "$base.mcap" --rate 50 \
      --frame "$frame" >/dev/null || fail "omnitraj export --format mcap ($name, $frame)"
    read_rosbag "$base.bag" "$base.ref.json" || fail "the bag of $name ($frame) does not read back"
    read_mcap "$base.mcap" "$base.ref.json" || fail "the MCAP of $name ($frame) does not read back"
  done
done
# Absolute stamps (--start-time, s since the epoch): split exactly into seconds and nanoseconds.
base="$work/slot_tilt_rotor"
start=1767225600.25
for format in rosbag mcap; do
  "$omnitraj" export "$base.traj.json" --problem "$src/examples/slot_tilt_rotor.json" \
    --format "$format" -o "$work/stamped.$format" --rate 50 --frame enu --start-time "$start" \
    >/dev/null || fail "omnitraj export --format $format --start-time $start"
done
read_rosbag "$work/stamped.rosbag" "$base.enu.ref.json" --start-time "$start" ||
  fail "the bag with --start-time $start does not read back"
read_mcap "$work/stamped.mcap" "$base.enu.ref.json" --start-time "$start" ||
  fail "the MCAP with --start-time $start does not read back"

# The same export twice gives the same bytes (no stale memory in CDR padding, no clock).
for format in rosbag mcap; do
  "$omnitraj" export "$base.traj.json" --problem "$src/examples/slot_tilt_rotor.json" \
    --format "$format" -o "$work/again.$format" --rate 50 --frame enu >/dev/null ||
    fail "omnitraj export --format $format (again)"
done
cmp -s "$work/again.rosbag" "$base.enu.bag" || fail "two rosbag exports of one plan differ"
cmp -s "$work/again.mcap" "$base.enu.mcap" || fail "two mcap exports of one plan differ"
leftover=$(ls -A "$work/tmp")
[ -z "$leftover" ] || fail "temporary files left behind: $leftover"

# The readers can fail: the ENU files against the NED values...
if read_rosbag "$base.enu.bag" "$base.ned.ref.json" 2>"$work/err"; then
  fail "read_rosbag accepted an ENU bag as NED"
fi
grep -q "mismatches" "$work/err" || fail "read_rosbag: unexpected message: $(head -3 "$work/err")"
if read_mcap "$base.enu.mcap" "$base.ned.ref.json" 2>"$work/err"; then
  fail "read_mcap accepted an ENU file as NED"
fi
grep -q "mismatches" "$work/err" || fail "read_mcap: unexpected message: $(head -3 "$work/err")"

# ... and an MCAP file with one bit changed in its middle (inside the chunk of messages) or near
# its end (the summary), which the CRCs must catch.
size=$(stat -c %s "$base.enu.mcap")
for position in $((size / 2)) $((size - 100)); do
  "$python" - "$base.enu.mcap" "$work/corrupt.mcap" "$position" <<'EOF'
import sys
data = bytearray(open(sys.argv[1], "rb").read())
data[int(sys.argv[3])] ^= 0x10
open(sys.argv[2], "wb").write(data)
EOF
  if read_mcap "$work/corrupt.mcap" "$base.enu.ref.json" 2>"$work/err"; then
    fail "read_mcap accepted an MCAP file with byte $position of $size changed"
  fi
  grep -qi "crc" "$work/err" ||
    fail "read_mcap refused byte $position changed but not by a CRC: $(head -3 "$work/err")"
done

echo "export_ros_test: rosbag and mcap read back for slot and slot_tilt_rotor in enu and ned"
