#!/usr/bin/env python3
"""Figures of an `omnitraj fly` log (omnitraj-flight/1): the flown path over the revealed map
(top view, the replans marked where they switched) and the histogram of the replan latency.

Usage: plot_flight.py LOG.json --out DIR [--quiet]
Needs matplotlib and numpy (Debian: python3-matplotlib); exits 2 with a message otherwise.
"""
import argparse
import json
import os
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--out", required=True)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as e:
        sys.exit(f"plot_flight.py: needs matplotlib and numpy ({e}); on Debian: "
                 "apt-get install python3-matplotlib, and run it with /usr/bin/python3")
    with open(args.log, encoding="utf-8") as f:
        log = json.load(f)
    if log.get("format") != "omnitraj-flight/1":
        sys.exit(f"plot_flight.py: {args.log}: not an omnitraj-flight/1 file")
    flown = np.array(log["flown"], dtype=float).reshape(-1, 8)
    fig, ax = plt.subplots(figsize=(7, 7))
    for b in log["revealed_map"].get("boxes", []):
        lo, hi = b["min"], b["max"]
        ax.add_patch(plt.Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1],
                                   color="0.35", lw=0))
    ax.plot(flown[:, 1], flown[:, 2], "-", color="tab:blue", lw=1.5, label="flown")
    t_replan = [r["t"] for r in log["replans"] if r["switched"]]
    if len(t_replan):
        idx = np.searchsorted(flown[:, 0], t_replan).clip(0, len(flown) - 1)
        ax.plot(flown[idx, 1], flown[idx, 2], ".", color="tab:orange", ms=4, label="replans")
    ax.plot(*log["start"][:2], "go", label="start")
    ax.plot(*log["goal"][:2], "r*", ms=12, label="goal")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    s = log["statistics"]
    ax.set_title(f"{log['outcome']}: {log['flight_time']:.1f} s, {s['replans']} replans; "
                 f"revealed voxels in grey", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "flight_path.png"), dpi=120)
    plt.close(fig)

    lat = [r["latency_ms"] for r in log["replans"][1:]]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    if lat:
        ax.hist(lat, bins=min(40, max(5, len(lat) // 3)), color="tab:blue")
    ax.axvline(1e3 * log["options"]["replan_period"], color="tab:red", ls="--",
               label="replan period")
    ax.set_xlabel("replan latency (front end + plan) [ms]")
    ax.set_ylabel("replans")
    ax.set_title(f"p50 {s['latency_p50_ms']:.1f} ms, p99 {s['latency_p99_ms']:.1f} ms",
                 fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "flight_latency.png"), dpi=120)
    plt.close(fig)
    if not args.quiet:
        print(f"wrote flight_path.png, flight_latency.png in {args.out}")


if __name__ == "__main__":
    main()
