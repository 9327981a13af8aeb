#!/usr/bin/python3
"""read_px4_csv.py CSV REFERENCE.json MAX_THRUST

The independent reader of `omnitraj export --format px4-csv`: reads CSV with the standard
library's csv module and compares every column of every row with the reference values
(tests/tools/export_reference, in the frame the export was sampled in) to 1e-9, absolute for
values up to 1 and relative above; the quaternion up to sign, the timestamp exactly (the
reference's t in microseconds, rounded half away from zero). Exits 1 on any difference.

It also checks itself: the same comparison run on a copy of the rows with one value moved by
1e-6 must fail, so a comparison that passes everything cannot go unnoticed.
"""

import csv
import json
import math
import sys

TOLERANCE = 1e-9


def expected_header(rotors, tilting):
    names = ["timestamp"]

    def vector(name, n):
        names.extend(f"{name}[{i}]" for i in range(n))

    for field in ("position", "velocity", "acceleration", "jerk"):
        vector(f"trajectory_setpoint.{field}", 3)
    names += ["trajectory_setpoint.yaw", "trajectory_setpoint.yawspeed"]
    vector("vehicle_attitude_setpoint.q_d", 4)
    vector("vehicle_attitude_setpoint.thrust_body", 3)
    names += ["vehicle_rates_setpoint.roll", "vehicle_rates_setpoint.pitch",
              "vehicle_rates_setpoint.yaw"]
    vector("thrust_body_n", 3)
    vector("torque_body_nm", 3)
    vector("angular_acceleration", 3)
    if rotors:
        vector("rotor_thrust_n", rotors)
        if tilting:
            vector("rotor_tilt_rad", rotors)
    return names


def microseconds(t):
    """std::llround(t * 1e6) for t >= 0 (Python's round() would round half to even)."""
    x = t * 1e6
    whole = math.floor(x)
    return int(whole) + (1 if x - whole >= 0.5 else 0)


def expected_row(s, max_thrust):
    """The reference setpoint as {column: value}; the quaternion is handled apart."""
    row = {"timestamp": microseconds(s["t"])}

    def vector(name, values):
        for i, v in enumerate(values):
            row[f"{name}[{i}]"] = v

    for field in ("position", "velocity", "acceleration", "jerk"):
        vector(f"trajectory_setpoint.{field}", s[field])
    row["trajectory_setpoint.yaw"] = math.nan
    row["trajectory_setpoint.yawspeed"] = math.nan
    vector("vehicle_attitude_setpoint.thrust_body", [f / max_thrust for f in s["thrust_body"]])
    for name, v in zip(("roll", "pitch", "yaw"), s["angular_velocity_body"]):
        row[f"vehicle_rates_setpoint.{name}"] = v
    vector("thrust_body_n", s["thrust_body"])
    vector("torque_body_nm", s["torque_body"])
    vector("angular_acceleration", s["angular_acceleration_body"])
    if "rotor_thrust" in s:
        vector("rotor_thrust_n", s["rotor_thrust"])
        vector("rotor_tilt_rad", s["rotor_tilt"])
    return row


def close(value, ref):
    if math.isnan(ref):
        return math.isnan(value)
    return abs(value - ref) <= TOLERANCE * max(1.0, abs(ref))


def compare(header, rows, reference, max_thrust, report):
    """The number of differences between the CSV (header, rows) and the reference."""
    failures = 0

    def fail(message):
        nonlocal failures
        if failures < 20:
            report(message)
        failures += 1

    setpoints = reference["setpoints"]
    rotors = len(setpoints[0].get("rotor_thrust", [])) if setpoints else 0
    tilting = bool(setpoints and setpoints[0].get("rotor_tilt"))
    want = expected_header(rotors, tilting)
    if header != want:
        fail(f"header {header} is not {want}")
        return failures
    if len(rows) != len(setpoints):
        fail(f"{len(rows)} rows for {len(setpoints)} setpoints")
    q_columns = [f"vehicle_attitude_setpoint.q_d[{i}]" for i in range(4)]
    for k, (row, s) in enumerate(zip(rows, setpoints)):
        if len(row) != len(header):
            fail(f"row {k + 2} has {len(row)} fields for {len(header)} columns")
            continue
        try:
            values = dict(zip(header, (float(v) for v in row)))
            timestamp = int(row[0])
        except ValueError as e:
            fail(f"row {k + 2}: {e}")
            continue
        expected = expected_row(s, max_thrust)
        if timestamp != expected["timestamp"]:
            fail(f"row {k + 2} (t = {s['t']}): timestamp {timestamp}, "
                 f"expected {expected['timestamp']}")
        for name, ref in expected.items():
            if name != "timestamp" and not close(values[name], ref):
                fail(f"row {k + 2} (t = {s['t']}): {name} = {values[name]!r}, "
                     f"reference {ref!r}")
        q = [values[c] for c in q_columns]
        ref_q = s["attitude"]
        sign = -1.0 if sum(a * b for a, b in zip(q, ref_q)) < 0 else 1.0
        for c, a, b in zip(q_columns, q, ref_q):
            if not close(a, sign * b):
                fail(f"row {k + 2} (t = {s['t']}): {c} = {a!r}, reference {sign * b!r}")
    return failures


def main(argv):
    if len(argv) != 4:
        print("usage: read_px4_csv.py CSV REFERENCE.json MAX_THRUST", file=sys.stderr)
        return 2
    path, reference_path, max_thrust = argv[1], argv[2], float(argv[3])
    with open(reference_path, encoding="utf-8") as f:
        reference = json.load(f)
    with open(path, newline="", encoding="utf-8") as f:
        table = list(csv.reader(f))
    if not table:
        print(f"read_px4_csv: {path} is empty", file=sys.stderr)
        return 1
    header, rows = table[0], table[1:]

    def report(message):
        print(f"read_px4_csv: {message}", file=sys.stderr)

    failures = compare(header, rows, reference, max_thrust, report)
    if failures:
        report(f"{failures} differences in {path}")
        return 1

    # Self-check: one value moved by 1e-6 (a position, then a rotor command if any) is caught.
    for column in ("trajectory_setpoint.position[1]", "rotor_thrust_n[0]"):
        if column not in header or not rows:
            continue
        j = header.index(column)
        moved = [list(r) for r in rows]
        moved[len(moved) // 2][j] = repr(float(moved[len(moved) // 2][j]) + 1e-6)
        if compare(header, moved, reference, max_thrust, lambda m: None) != 1:
            report(f"self-check: a value of {column} moved by 1e-6 was not caught")
            return 1

    print(f"read_px4_csv: {path}: {len(rows)} rows x {len(header)} columns agree with the "
          f"reference to {TOLERANCE:g} (quaternion up to sign, timestamps exactly)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
