#!/usr/bin/python3
"""Reads an `omnitraj export --format rosbag` bag with ROS 1's own Python reader (Debian's
python3-rosbag: it decodes each message from the definition stored in the bag, independently of
omnitraj's C++ writer) and checks every topic, every count and every value against the
reference values of tests/tools/export_reference (JSON) to 1e-9.

usage: /usr/bin/python3 read_rosbag.py BAG REFERENCE.json [--start-time S]
       [--world-frame map] [--body-frame base_link]
Exits 0 when everything matches, 1 with the first mismatches listed otherwise, 2 on bad use.
"""

import argparse
import json
import math
import sys

try:
    import rosbag
except ImportError as e:  # the python3 on PATH may lack Debian's packages
    sys.exit(f"read_rosbag: cannot import rosbag ({e}); run it with /usr/bin/python3")

TOL = 1e-9
MAX_REPORTED = 20


class Checker:
    def __init__(self):
        self.errors = []

    def fail(self, where, what):
        self.errors.append(f"{where}: {what}")

    def true(self, cond, where, what):
        if not cond:
            self.fail(where, what)
        return cond

    def equal(self, got, want, where):
        return self.true(got == want, where, f"got {got!r}, expected {want!r}")

    def close(self, got, want, where):
        if not (abs(got - want) <= TOL * max(1.0, abs(want))):
            self.fail(where, f"got {got!r}, expected {want!r} (difference {got - want:.3g})")

    def vector(self, got, want, where):
        if self.equal(len(got), len(want), where + " length"):
            for i, (g, w) in enumerate(zip(got, want)):
                self.close(g, w, f"{where}[{i}]")

    def quaternion(self, got, want, where):
        # got and want as [w, x, y, z]; q and -q are the same attitude.
        plus = max(abs(g - w) for g, w in zip(got, want))
        minus = max(abs(g + w) for g, w in zip(got, want))
        if not min(plus, minus) <= TOL:
            self.fail(where, f"got {got}, expected {want} up to sign")


def xyz(v):
    return [v.x, v.y, v.z]


def wxyz(q):
    return [q.w, q.x, q.y, q.z]


def rotate(q, v):
    """R(q) v for a unit quaternion q = [w, x, y, z] (body -> world)."""
    w, x, y, z = q
    r = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]


def seconds(t):
    """A rospy Time or Duration as float seconds."""
    return t.secs + t.nsecs * 1e-9


def nanoseconds(start_time, t=0.0):
    """start_time + t in integer nanoseconds, the two added exactly."""
    whole = math.floor(start_time)
    return int(whole) * 10**9 + round((start_time - whole) * 1e9) + round(t * 1e9)


def check_stamp(c, stamp, want_ns, where):
    # To the nanosecond the writer rounds to (one either way for the rounding of t * 1e9).
    got = stamp.secs * 10**9 + stamp.nsecs
    if not abs(got - want_ns) <= 1:
        c.fail(where, f"stamp {got} ns, expected {want_ns} ns")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bag")
    p.add_argument("reference")
    p.add_argument("--start-time", type=float, default=0.0)
    p.add_argument("--world-frame", default="map")
    p.add_argument("--body-frame", default="base_link")
    a = p.parse_args()

    with open(a.reference) as f:
        ref = json.load(f)
    samples = ref["setpoints"]
    rotors = "rotor_thrust" in samples[0]
    n_rotors = len(samples[0]["rotor_thrust"]) if rotors else 0
    tilting = rotors and len(samples[0].get("rotor_tilt", [])) > 0
    c = Checker()

    expected_types = {
        "/omnitraj/trajectory": "trajectory_msgs/MultiDOFJointTrajectory",
        "/omnitraj/path": "nav_msgs/Path",
    }
    if rotors:
        expected_types["/omnitraj/rotors"] = "trajectory_msgs/JointTrajectory"

    try:
        bag = rosbag.Bag(a.bag)
    except Exception as e:  # rosbag raises several kinds
        print(f"read_rosbag: {a.bag}: cannot open: {e}", file=sys.stderr)
        return 1
    with bag:
        info = bag.get_type_and_topic_info()
        c.equal(sorted(info.topics), sorted(expected_types), "topics")
        for topic, want in expected_types.items():
            if topic in info.topics:
                c.equal(info.topics[topic].msg_type, want, topic + " type")
                c.equal(info.topics[topic].message_count, 1, topic + " message count")
        messages = {}
        record_times = {}
        for topic, msg, t, header in bag.read_messages(return_connection_header=True):
            messages[topic] = msg
            record_times[topic] = t
            # Latched, so that `rosbag play` hands the one message to late subscribers.
            c.true(header.get("latching") in (b"1", "1"), topic, "is not latched")

    # librosbag refuses times before ros::TIME_MIN (1 ns): relative bags are stamped there.
    start_ns = nanoseconds(a.start_time)
    record_time = start_ns if start_ns > 0 else 1
    for topic, t in record_times.items():
        check_stamp(c, t, record_time, topic + " record time")

    traj = messages.get("/omnitraj/trajectory")
    if traj is not None:
        w = "/omnitraj/trajectory"
        c.equal(traj.header.frame_id, a.world_frame, w + " header.frame_id")
        check_stamp(c, traj.header.stamp, start_ns, w + " header.stamp")
        c.equal(list(traj.joint_names), [a.body_frame], w + " joint_names")
        if c.equal(len(traj.points), len(samples), w + " points"):
            for k, (pt, s) in enumerate(zip(traj.points, samples)):
                at = f"{w} points[{k}]"
                if not (c.equal(len(pt.transforms), 1, at + " transforms")
                        and c.equal(len(pt.velocities), 1, at + " velocities")
                        and c.equal(len(pt.accelerations), 1, at + " accelerations")):
                    continue
                c.close(seconds(pt.time_from_start), s["t"], at + " time_from_start")
                c.vector(xyz(pt.transforms[0].translation), s["position"], at + " translation")
                c.quaternion(wxyz(pt.transforms[0].rotation), s["attitude"], at + " rotation")
                c.vector(xyz(pt.velocities[0].linear), s["velocity"], at + " velocity.linear")
                # The angular parts are in the world frame (mav_msgs' convention).
                c.vector(xyz(pt.velocities[0].angular), s["angular_velocity_world"],
                         at + " velocity.angular")
                c.vector(xyz(pt.accelerations[0].linear), s["acceleration"],
                         at + " acceleration.linear")
                c.vector(xyz(pt.accelerations[0].angular),
                         rotate(s["attitude"], s["angular_acceleration_body"]),
                         at + " acceleration.angular")

    path = messages.get("/omnitraj/path")
    if path is not None:
        w = "/omnitraj/path"
        c.equal(path.header.frame_id, a.world_frame, w + " header.frame_id")
        check_stamp(c, path.header.stamp, start_ns, w + " header.stamp")
        if c.equal(len(path.poses), len(samples), w + " poses"):
            for k, (ps, s) in enumerate(zip(path.poses, samples)):
                at = f"{w} poses[{k}]"
                c.equal(ps.header.frame_id, a.world_frame, at + " header.frame_id")
                check_stamp(c, ps.header.stamp, nanoseconds(a.start_time, s["t"]),
                            at + " header.stamp")
                c.vector(xyz(ps.pose.position), s["position"], at + " position")
                c.quaternion(wxyz(ps.pose.orientation), s["attitude"], at + " orientation")

    rot = messages.get("/omnitraj/rotors")
    if rot is not None:
        w = "/omnitraj/rotors"
        names = [f"rotor_{i}_thrust" for i in range(n_rotors)]
        if tilting:
            names += [f"rotor_{i}_tilt" for i in range(n_rotors)]
        c.equal(rot.header.frame_id, a.body_frame, w + " header.frame_id")
        check_stamp(c, rot.header.stamp, start_ns, w + " header.stamp")
        c.equal(list(rot.joint_names), names, w + " joint_names")
        if c.equal(len(rot.points), len(samples), w + " points"):
            for k, (pt, s) in enumerate(zip(rot.points, samples)):
                at = f"{w} points[{k}]"
                c.close(seconds(pt.time_from_start), s["t"], at + " time_from_start")
                c.vector(list(pt.positions), s["rotor_thrust"] + s.get("rotor_tilt", []),
                         at + " positions")
                for field in ("velocities", "accelerations", "effort"):
                    c.equal(len(getattr(pt, field)), 0, f"{at} {field} length")

    if c.errors:
        print(f"read_rosbag: {a.bag}: {len(c.errors)} mismatches against {a.reference}:",
              file=sys.stderr)
        for e in c.errors[:MAX_REPORTED]:
            print("  " + e, file=sys.stderr)
        if len(c.errors) > MAX_REPORTED:
            print(f"  ... and {len(c.errors) - MAX_REPORTED} more", file=sys.stderr)
        return 1
    print(f"read_rosbag: {a.bag}: {len(messages)} topics, {len(samples)} setpoints each, "
          f"all values within {TOL:g} of {a.reference}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
