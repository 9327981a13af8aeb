#!/usr/bin/python3
"""Figures of `omnitraj study report` (PNG), from the CSV files it writes into its folder.

    tools/plot_study.py DIR

reads and writes in DIR:
  profile_time_to_target.csv -> profile_time_to_target.png   Dolan-More profile of the time to
                                                             target, one step curve per variant
  profile_cost.csv           -> profile_cost.png             the same for the final cost
  success_budget.csv         -> success_budget.png           share of each variant's runs
                                                             verified within a solve-time budget

The report command calls this script itself; run it by hand to redraw. Needs matplotlib:
Debian's python3-matplotlib is for /usr/bin/python3 (another interpreter re-runs the script
with that one).
"""

import csv
import os
import sys


def import_matplotlib():
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from plot_support import import_pyplot
    return import_pyplot("plot_study.py")


def read_profile(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    variants = rows[0][1:]
    taus = [float(r[0]) for r in rows[1:]]
    rho = [[float(r[1 + v]) for r in rows[1:]] for v in range(len(variants))]
    return variants, taus, rho


def plot_profile(plt, path, out, title):
    variants, taus, rho = read_profile(path)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    # Beyond a factor 1000 a profile says nothing more (a time of 0, an initial guess already
    # on target, makes every other ratio huge); the curves end at the right edge.
    right = min(max(taus) * 1.5, 1000.0) if taus and max(taus) > 1 else 2.0
    for name, r in zip(variants, rho):
        # A step at every ratio, held to the right edge: rho is constant between the steps.
        ax.step(taus + [right], r + [r[-1] if r else 0.0], where="post", label=name)
    ax.set_xscale("log")
    ax.set_xlim(1.0, right)
    from matplotlib.ticker import NullFormatter, ScalarFormatter
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("tau (ratio to the best variant on each problem, log scale)")
    ax.set_ylabel("share of problems within tau of the best")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def plot_budget(plt, path, out):
    curves = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            curves.setdefault(row["variant"], []).append((float(row["solve_time_ms"]), float(row["share"])))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for name, points in curves.items():
        t = [p[0] for p in points]
        s = [p[1] for p in points]
        ax.step([t[0]] + t, [0.0] + s, where="post", label=name)
    ax.set_xscale("log")
    ax.set_ylim(0.0, 1.02)
    ax.set_xlabel("solve-time budget, ms (log scale)")
    ax.set_ylabel("share of runs verified within the budget")
    ax.set_title("Success within a time budget")
    ax.grid(True, which="both", alpha=0.3)
    if curves:
        ax.legend(fontsize="small", loc="lower right")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_study.py DIR (the folder `omnitraj study report -o DIR` wrote)")
    folder = sys.argv[1]
    needed = ["profile_time_to_target.csv", "profile_cost.csv", "success_budget.csv"]
    missing = [n for n in needed if not os.path.isfile(os.path.join(folder, n))]
    if missing:
        sys.exit(f"plot_study.py: {folder}: missing {', '.join(missing)} (run omnitraj study report first)")
    plt = import_matplotlib()
    plot_profile(plt, os.path.join(folder, "profile_time_to_target.csv"),
                 os.path.join(folder, "profile_time_to_target.png"), "Performance profile: time to target")
    plot_profile(plt, os.path.join(folder, "profile_cost.csv"),
                 os.path.join(folder, "profile_cost.png"), "Performance profile: final cost")
    plot_budget(plt, os.path.join(folder, "success_budget.csv"), os.path.join(folder, "success_budget.png"))


if __name__ == "__main__":
    main()
