#!/usr/bin/env python3
"""Figures of an omnitraj trajectory, in the style of the paper's.

    plot_trajectory.py --problem PROBLEM.json --trajectory TRAJ.json --out DIR
                       [--map MAP.json] [--path PATH.json] [--body-every S] [--quiet]

Writes into DIR:
  dynamics.png  speed, acceleration and angular-speed norms over time, the limits dashed
  attitude.png  roll, pitch and yaw (Z-Y-X Euler angles of the attitude) over time
  top_view.png  obstacles, corridor polytopes, path, trajectory and the body seen from above
  view_3d.png   the same in 3-D
  rotors.png    (with vehicle.actuators) every rotor's thrust and, for a tilt-rotor, tilt and
                tilt rate over time against their ranges (the trajectory file's rotor_limits)

Needs numpy and matplotlib (Debian: sudo apt-get install python3-matplotlib); when the
python3 that runs it lacks them, it re-runs itself with /usr/bin/python3 (plot_support.py). Reads the
files omnitraj writes (omnitraj-problem/1, omnitraj-trajectory/1, omnitraj-map/1).
"""
import argparse
import itertools
import json
import math
import os
import sys

from plot_support import import_pyplot

plt = import_pyplot("plot_trajectory.py")
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

LIMIT_DEFAULTS = {"velocity": 0.8, "acceleration": 5.0, "angular_velocity": 0.8}


def load(path):
    with open(path) as f:
        return json.load(f)


def rotation(q):
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def euler_zyx(q):
    """Roll, pitch, yaw in degrees of unit quaternions q (N x 4, [w, x, y, z])."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return [np.degrees(np.unwrap(a)) for a in (roll, pitch, yaw)]


def polytope_vertices(A, b):
    """Vertices of {p : A p <= b} by plane triples (the polytopes are small)."""
    A = np.asarray(A, float)
    b = np.asarray(b, float)
    n = np.linalg.norm(A, axis=1)
    A, b = A / n[:, None], b / n
    scale = max(1.0, np.abs(b).max())
    verts = []
    for i, j, k in itertools.combinations(range(len(b)), 3):
        M = A[[i, j, k]]
        if abs(np.linalg.det(M)) < 1e-9:
            continue
        v = np.linalg.solve(M, b[[i, j, k]])
        if np.all(A @ v - b <= 1e-7 * scale):
            if not any(np.linalg.norm(v - u) < 1e-6 * scale for u in verts):
                verts.append(v)
    return np.array(verts), A, b


def faces_of(verts, A, b):
    """Polygons (lists of 3-D points) of each plane that carries at least three vertices."""
    faces = []
    scale = max(1.0, np.abs(b).max())
    for nrm, d in zip(A, b):
        on = verts[np.abs(verts @ nrm - d) <= 1e-6 * scale]
        if len(on) < 3:
            continue
        c = on.mean(axis=0)
        u = on[0] - c
        u /= np.linalg.norm(u) or 1.0
        v = np.cross(nrm, u)
        ang = np.arctan2((on - c) @ v, (on - c) @ u)
        faces.append(on[np.argsort(ang)])
    return faces


def hull_2d(points):
    """Convex hull (monotone chain) of 2-D points, counter-clockwise."""
    pts = sorted(set(map(tuple, np.round(points, 9))))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def vehicle_shape(problem):
    """The body's vertices: the list itself, or for a shape read from a mesh the hull that
    omnitraj's problem writer stores beside the mesh's name (a mesh named in a hand-written
    problem has none here: omnitraj reads meshes, this script does not)."""
    shape = problem["vehicle"]["shape"]
    if isinstance(shape, dict) and "hull" in shape:
        shape = shape["hull"]
    if not isinstance(shape, list):
        raise SystemExit("plot_trajectory: vehicle.shape names a mesh without its hull; "
                         "write the problem with omnitraj (corridor, demo) to have it")
    return np.array(shape, float)


def body_faces(shape):
    """Faces of the convex hull of the body's vertices (body frame)."""
    shape = np.asarray(shape, float)
    faces = []
    normals = []
    for i, j, k in itertools.combinations(range(len(shape)), 3):
        nrm = np.cross(shape[j] - shape[i], shape[k] - shape[i])
        if np.linalg.norm(nrm) < 1e-9:
            continue
        nrm /= np.linalg.norm(nrm)
        s = (shape - shape[i]) @ nrm
        if s.min() < -1e-9 and s.max() > 1e-9:
            continue
        if s.max() > 1e-9:
            nrm = -nrm
        if any(np.linalg.norm(nrm - m) < 1e-7 for m in normals):
            continue
        normals.append(nrm)
        idx = np.where(np.abs((shape - shape[i]) @ nrm) <= 1e-9)[0]
        c = shape[idx].mean(axis=0)
        u = shape[idx[0]] - c
        u /= np.linalg.norm(u)
        v = np.cross(nrm, u)
        ang = np.arctan2((shape[idx] - c) @ v, (shape[idx] - c) @ u)
        faces.append(idx[np.argsort(ang)])
    return faces


def ring_frame(axis):
    n = np.asarray(axis, float)
    n /= np.linalg.norm(n)
    helper = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    u = np.cross(n, helper)
    u /= np.linalg.norm(u)
    return n, u, np.cross(n, u)


def limits_of(problem):
    out = dict(LIMIT_DEFAULTS)
    for term in problem.get("penalties", []):
        if term.get("type") in out and "max" in term:
            out[term["type"]] = float(term["max"])
    return out


def plot_dynamics(traj, problem, out):
    s = traj["samples"]
    t = np.array([x["t"] for x in s])
    lim = limits_of(problem)
    rows = [("velocity", "speed |v| (m/s)", "velocity"),
            ("acceleration", "acceleration |a| (m/s²)", "acceleration"),
            ("angular_velocity", "angular speed |ω| (rad/s)", "angular_velocity")]
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    for ax, (key, label, term) in zip(axes, rows):
        norm = np.linalg.norm(np.array([x[key] for x in s], float), axis=1)
        ax.plot(t, norm, color="tab:blue", lw=1.2)
        ax.axhline(lim[term], color="tab:red", ls="--", lw=1.0, label=f"limit {lim[term]:g}")
        ax.set_ylabel(label)
        ax.set_ylim(0, max(lim[term], norm.max()) * 1.15)
        ax.legend(loc="lower right", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"Dynamic profiles ({traj.get('status', '?')}, duration "
                 f"{traj.get('duration', t[-1]):.1f} s)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "dynamics.png"), dpi=130)
    plt.close(fig)


def plot_attitude(traj, out):
    s = traj["samples"]
    t = np.array([x["t"] for x in s])
    q = np.array([x["attitude"] for x in s], float)
    roll, pitch, yaw = euler_zyx(q)
    fig, ax = plt.subplots(figsize=(8, 3.6))
    ax.plot(t, roll, label="roll")
    ax.plot(t, pitch, label="pitch")
    ax.plot(t, yaw, label="yaw")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("angle (deg, Z-Y-X Euler)")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("Attitude along the trajectory")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "attitude.png"), dpi=130)
    plt.close(fig)


def plot_rotors(traj, out):
    """Thrust (and tilt and tilt rate) per rotor against the ranges the trajectory file states."""
    s = traj["samples"]
    limits = traj.get("rotor_limits")
    if not s or "rotor_thrust" not in s[0] or not limits:
        return False
    t = np.array([x["t"] for x in s])
    thrust = np.array([x["rotor_thrust"] for x in s], float)
    tilting = "rotor_tilt" in s[0]
    rates = "rotor_tilt_rate" in s[0]
    rows = 1 + tilting + rates
    fig, axes = plt.subplots(rows, 1, figsize=(8, 1.0 + 2.4 * rows), sharex=True, squeeze=False)
    ax = axes[0][0]
    for i in range(thrust.shape[1]):
        ax.plot(t, thrust[:, i], lw=1.0, label=f"rotor {i}")
    lo = min(r[0] for r in limits["thrust_range"])
    hi = max(r[1] for r in limits["thrust_range"])
    for v in (lo, hi):
        ax.axhline(v, color="tab:red", ls="--", lw=1.0)
    ax.set_ylabel("thrust (N)")
    ax.set_ylim(min(lo, thrust.min()) - 0.05 * (hi - lo), max(hi, thrust.max()) + 0.05 * (hi - lo))
    ax.legend(fontsize=7, ncol=min(6, thrust.shape[1]), loc="upper right")
    ax.grid(alpha=0.3)
    if tilting:
        tilt = np.degrees(np.array([x["rotor_tilt"] for x in s], float))
        ax = axes[1][0]
        for i in range(tilt.shape[1]):
            ax.plot(t, tilt[:, i], lw=1.0)
        for v in (min(r[0] for r in limits["tilt_range"]), max(r[1] for r in limits["tilt_range"])):
            ax.axhline(math.degrees(v), color="tab:red", ls="--", lw=1.0)
        ax.set_ylabel("tilt (deg)")
        ax.grid(alpha=0.3)
    if rates:
        rate = np.array([x["rotor_tilt_rate"] for x in s], float)
        ax = axes[-1][0]
        for i in range(rate.shape[1]):
            ax.plot(t, rate[:, i], lw=1.0)
        if "tilt_rate_limit" in limits:
            for v in (-limits["tilt_rate_limit"], limits["tilt_rate_limit"]):
                ax.axhline(v, color="tab:red", ls="--", lw=1.0)
        ax.set_ylabel("tilt rate (rad/s)")
        ax.grid(alpha=0.3)
    axes[-1][0].set_xlabel("time (s)")
    fig.suptitle("Rotors: minimum-norm allocation of the body wrench (ranges dashed)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rotors.png"), dpi=130)
    plt.close(fig)
    return True


def body_poses(traj, every):
    s = traj["samples"]
    t = np.array([x["t"] for x in s])
    picks = np.unique(np.searchsorted(t, np.arange(0.0, t[-1] + 1e-9, every)).clip(0, len(t) - 1))
    return [(np.array(s[i]["position"], float), rotation(s[i]["attitude"])) for i in picks]


def plot_top(traj, problem, obstacle_map, path, corridor, every, out):
    fig, ax = plt.subplots(figsize=(8, 8))
    polys = [hull_2d(v[:, :2]) for v, _, _ in corridor if len(v) >= 3]
    ax.add_collection(PolyCollection(polys, facecolor=(0.55, 0.75, 1.0, 0.25),
                                     edgecolor=(0.3, 0.5, 0.9, 0.6), lw=0.6))
    if obstacle_map:
        for c in obstacle_map.get("cylinders", []):
            ax.add_patch(plt.Circle(c["center"], c["radius"], color="0.35"))
        for r in obstacle_map.get("rings", []):
            n, u, v = ring_frame(r["axis"])
            th = np.linspace(0, 2 * np.pi, 80)
            pts = np.array(r["center"]) + r["radius"] * (np.outer(np.cos(th), u) + np.outer(np.sin(th), v))
            ax.plot(pts[:, 0], pts[:, 1], color="tab:orange", lw=max(1.0, 40 * r["thickness"]))
        for b in obstacle_map.get("boxes", []):
            lo, hi = b["min"], b["max"]
            ax.add_patch(plt.Rectangle(lo[:2], hi[0] - lo[0], hi[1] - lo[1], color="0.45"))
        lo, hi = obstacle_map["bounds"]["min"], obstacle_map["bounds"]["max"]
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
    if path:
        p = np.array(path["path"], float)
        ax.plot(p[:, 0], p[:, 1], "k--", lw=0.8, label="path (A*, shortened)")
    shape = vehicle_shape(problem)
    for pos, R in body_poses(traj, every):
        world = pos + shape @ R.T
        h = hull_2d(world[:, :2])
        ax.fill(h[:, 0], h[:, 1], facecolor=(0.1, 0.2, 0.6, 0.35), edgecolor=(0.1, 0.2, 0.6, 0.8), lw=0.5)
    p = np.array([x["position"] for x in traj["samples"]], float)
    ax.plot(p[:, 0], p[:, 1], color="tab:red", lw=1.2, label="trajectory")
    ax.set_aspect("equal")
    if not obstacle_map:
        ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Top view: obstacles, corridor, body every %.1f s" % every)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "top_view.png"), dpi=130)
    plt.close(fig)


def plot_3d(traj, problem, obstacle_map, corridor, every, out):
    fig = plt.figure(figsize=(10, 8))
    ax = fig.add_subplot(111, projection="3d")
    if obstacle_map:
        quads = []
        th = np.linspace(0, 2 * np.pi, 13)
        for c in obstacle_map.get("cylinders", []):
            (cx, cy), r, (z0, z1) = c["center"], c["radius"], c["z"]
            for a, b in zip(th[:-1], th[1:]):
                p0 = (cx + r * math.cos(a), cy + r * math.sin(a))
                p1 = (cx + r * math.cos(b), cy + r * math.sin(b))
                quads.append([(p0[0], p0[1], z0), (p1[0], p1[1], z0), (p1[0], p1[1], z1), (p0[0], p0[1], z1)])
        ax.add_collection3d(Poly3DCollection(quads, facecolor=(0.45, 0.45, 0.45, 0.55), edgecolor="none"))
        tubes = []
        for r in obstacle_map.get("rings", []):
            n, u, v = ring_frame(r["axis"])
            c = np.array(r["center"], float)
            big = np.linspace(0, 2 * np.pi, 25)
            small = np.linspace(0, 2 * np.pi, 7)

            def at(a, b):
                radial = math.cos(a) * u + math.sin(a) * v
                return c + (r["radius"] + r["thickness"] * math.cos(b)) * radial + r["thickness"] * math.sin(b) * n

            for a0, a1 in zip(big[:-1], big[1:]):
                for b0, b1 in zip(small[:-1], small[1:]):
                    tubes.append([at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b1)])
        ax.add_collection3d(Poly3DCollection(tubes, facecolor=(1.0, 0.6, 0.1, 0.8), edgecolor="none"))
        for b in obstacle_map.get("boxes", []):
            lo, hi = np.array(b["min"], float), np.array(b["max"], float)
            A = np.vstack([np.eye(3), -np.eye(3)])
            verts, An, bn = polytope_vertices(A, np.concatenate([hi, -lo]))
            ax.add_collection3d(Poly3DCollection(faces_of(verts, An, bn), facecolor=(0.4, 0.4, 0.4, 0.6)))
    cfaces = []
    for verts, A, b in corridor:
        if len(verts) >= 4:
            cfaces.extend(faces_of(verts, A, b))
    ax.add_collection3d(Poly3DCollection(cfaces, facecolor=(0.55, 0.75, 1.0, 0.08),
                                         edgecolor=(0.3, 0.5, 0.9, 0.25), lw=0.3))
    shape = vehicle_shape(problem)
    bf = body_faces(shape)
    bodies = []
    for pos, R in body_poses(traj, every):
        world = pos + shape @ R.T
        bodies.extend(world[f] for f in bf)
    ax.add_collection3d(Poly3DCollection(bodies, facecolor=(0.1, 0.2, 0.7, 0.55), edgecolor=(0.05, 0.1, 0.4, 0.6), lw=0.3))
    p = np.array([x["position"] for x in traj["samples"]], float)
    ax.plot(p[:, 0], p[:, 1], p[:, 2], color="tab:red", lw=1.2)
    if obstacle_map:
        lo, hi = obstacle_map["bounds"]["min"], obstacle_map["bounds"]["max"]
    else:
        allv = np.vstack([v for v, _, _ in corridor if len(v)] + [p])
        lo, hi = allv.min(axis=0), allv.max(axis=0)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    span = np.array(hi, float) - np.array(lo, float)
    ax.set_box_aspect(span / span.max() * np.array([1, 1, 2]))
    ax.view_init(elev=35, azim=-60)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("3-D view: obstacles, corridor (light blue), body along the trajectory")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "view_3d.png"), dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--problem", required=True)
    ap.add_argument("--trajectory", required=True)
    ap.add_argument("--map")
    ap.add_argument("--path", help="path.json written by omnitraj demo (default: next to the problem)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--body-every", type=float, default=None,
                    help="seconds between drawn bodies (default: duration / 40)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()

    problem = load(args.problem)
    traj = load(args.trajectory)
    obstacle_map = load(args.map) if args.map else None
    path_file = args.path or os.path.join(os.path.dirname(args.problem) or ".", "path.json")
    path = load(path_file) if os.path.exists(path_file) else None
    os.makedirs(args.out, exist_ok=True)
    every = args.body_every or max(0.5, traj["samples"][-1]["t"] / 40.0)
    corridor = [polytope_vertices(p["A"], p["b"]) for p in problem["corridor"]]

    plot_dynamics(traj, problem, args.out)
    plot_attitude(traj, args.out)
    plot_top(traj, problem, obstacle_map, path, corridor, every, args.out)
    plot_3d(traj, problem, obstacle_map, corridor, every, args.out)
    names = ["dynamics.png", "attitude.png", "top_view.png", "view_3d.png"]
    if plot_rotors(traj, args.out):
        names.append("rotors.png")
    if not args.quiet:
        for name in names:
            print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
