#!/usr/bin/env python3
"""Tracking figure of an `omnitraj simulate` run (omnitraj-simulation/1).

    plot_simulation.py SIM.json [-o tracking.png] [--quiet]

One PNG with three panels over time: the position error (mm), the attitude error (degrees) and
the body's worst penetration of the corridor (m, the tolerance dashed; below zero is inside).
Needs matplotlib (Debian: apt-get install python3-matplotlib); when the python3 that runs it
lacks matplotlib, the script re-runs itself with /usr/bin/python3 (tools/plot_support.py).
"""
import argparse
import json
import os
import sys

from plot_support import import_pyplot

plt = import_pyplot("plot_simulation.py")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("simulation", help="omnitraj-simulation/1 file written by omnitraj simulate -o")
    ap.add_argument("-o", "--output", help="PNG to write (default: tracking.png beside the input)")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()

    try:
        with open(a.simulation) as f:
            sim = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"plot_simulation.py: {a.simulation}: cannot be read: {e}")
    if sim.get("format") != "omnitraj-simulation/1" or not sim.get("samples"):
        sys.exit(f"plot_simulation.py: {a.simulation}: format: not an omnitraj-simulation/1 file "
                 "with samples")

    s = sim["samples"]
    summary = sim.get("summary", {})
    t = [x["t"] for x in s]
    pos_mm = [1e3 * x["position_error_m"] for x in s]
    att_deg = [x["attitude_error_deg"] for x in s]
    pen = [x["penetration_m"] for x in s]
    tol = summary.get("corridor_tolerance_m")
    ctrl = sim.get("options", {}).get("controller", {})
    mode = "feed-forward + PD" if ctrl.get("feedback", True) else "feed-forward only"

    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(t, pos_mm)
    ax[0].set_ylabel("position error (mm)")
    ax[1].plot(t, att_deg)
    ax[1].set_ylabel("attitude error (deg)")
    ax[2].plot(t, pen)
    if tol is not None:
        ax[2].axhline(tol, color="tab:red", ls="--", lw=1, label=f"tolerance {tol:g} m")
        ax[2].legend(loc="lower right", fontsize=8)
    ax[2].set_ylabel("corridor penetration (m)")
    ax[2].set_xlabel("time (s)")
    for x in ax:
        x.grid(alpha=0.3)
    fig.suptitle(f"Simulated flight ({mode}): max error {max(pos_mm):.3g} mm, "
                 f"{max(att_deg):.3g} deg")
    fig.tight_layout()
    out = a.output or os.path.join(os.path.dirname(os.path.abspath(a.simulation)), "tracking.png")
    fig.savefig(out, dpi=120)
    if not a.quiet:
        print(f"plot_simulation.py: wrote {out}")


if __name__ == "__main__":
    main()
