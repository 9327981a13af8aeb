#!/usr/bin/python3
"""Charts from `omnitraj bench --jsonl FILE` rows (PNG, for a paper or a report).

    tools/plot_bench.py bench.jsonl [more.jsonl ...] -o plots/

writes into the output folder:
  time_per_piece.png   median solve time per piece for every solver, one bar per attitude map
                       (verified runs; whiskers from the 25th to the 75th percentile), log scale
  success_rate.png     share of verified runs for every solver, one bar per attitude map
  cost_vs_time.png     final cost against solve time, one point per run (filled: verified)
  time_to_target.png   median time until the cost came within the bench's --target-gap of
                       the best verified cost, one bar per attitude map (penalty form; runs
                       that never got there are left out: the table's "reached" counts them)
  by_setting.png       (only when settings were swept) median time per piece against each
                       combination of swept settings, one line per solver

Needs matplotlib: Debian's python3-matplotlib is for /usr/bin/python3 (an interpreter from
pyenv or a venv may not see it; this script then re-runs itself with /usr/bin/python3).
"""

import argparse
import json
import math
import os
import sys


def import_matplotlib():
    from plot_support import import_pyplot
    return import_pyplot("plot_bench.py")


def read_rows(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            for number, line in enumerate(f, 1):
                line = line.strip()
                if not line:
                    continue
                try:
                    rows.append(json.loads(line))
                except ValueError as e:
                    sys.exit("plot_bench.py: %s:%d: not JSON: %s" % (path, number, e))
    if not rows:
        sys.exit("plot_bench.py: no rows in %s" % ", ".join(paths))
    for key in ("solver", "attitude_map", "verified", "solve_time_ms", "pieces"):
        if key not in rows[0]:
            sys.exit("plot_bench.py: the rows lack '%s': are these omnitraj bench rows?" % key)
    return rows


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = (len(v) - 1) * q
    lo, hi = int(math.floor(k)), int(math.ceil(k))
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def per_piece(row):
    t, p = row.get("solve_time_ms"), row.get("pieces") or 0
    return t / p if t is not None and p > 0 else None


def settings_label(row):
    s = row.get("settings") or {}
    return " ".join("%s=%s" % (k, s[k]) for k in s) or "-"


def grouped_bars(plt, rows, solvers, maps, value, ylabel, title, path, log=False, whiskers=None):
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(solvers) * max(1, len(maps)) * 0.45 + 2), 4.2))
    width = 0.8 / max(1, len(maps))
    for m_index, m in enumerate(maps):
        xs, ys, lo, hi = [], [], [], []
        for s_index, s in enumerate(solvers):
            group = [r for r in rows if r["solver"] == s and r["attitude_map"] == m]
            y = value(group)
            if y is None or (isinstance(y, float) and math.isnan(y)):
                continue
            xs.append(s_index + (m_index - (len(maps) - 1) / 2.0) * width)
            ys.append(y)
            if whiskers:
                a, b = whiskers(group)
                lo.append(max(0.0, y - a))
                hi.append(max(0.0, b - y))
        kwargs = {"yerr": [lo, hi], "capsize": 3} if whiskers and xs else {}
        ax.bar(xs, ys, width=width, label=m, **kwargs)
    ax.set_xticks(range(len(solvers)))
    ax.set_xticklabels(solvers, rotation=30, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if log:
        ax.set_yscale("log")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(title="attitude map", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description="PNG charts from omnitraj bench JSON lines")
    parser.add_argument("jsonl", nargs="+", help="files written by omnitraj bench --jsonl")
    parser.add_argument("-o", "--out", default="bench_plots", help="output folder")
    args = parser.parse_args()
    plt = import_matplotlib()
    rows = read_rows(args.jsonl)
    os.makedirs(args.out, exist_ok=True)
    solvers = ordered(r["solver"] for r in rows)
    maps = ordered(r["attitude_map"] for r in rows)
    written = []

    def median_bars(values_of, ylabel, title, name):
        # Median per solver and map of values_of(group), whiskers at the quartiles, log scale.
        path = os.path.join(args.out, name)
        grouped_bars(plt, rows, solvers, maps,
                     lambda g: percentile(values_of(g), 0.5) if values_of(g) else None,
                     ylabel, title, path, log=True,
                     whiskers=lambda g: (percentile(values_of(g), 0.25),
                                         percentile(values_of(g), 0.75)))
        written.append(path)

    def verified_per_piece(group):
        return [per_piece(r) for r in group if r.get("verified") and per_piece(r) is not None]

    median_bars(verified_per_piece, "solve time per piece, ms (median of verified runs)",
                "Time per piece by solver and attitude map", "time_per_piece.png")

    path = os.path.join(args.out, "success_rate.png")
    grouped_bars(plt, rows, solvers, maps,
                 lambda g: 100.0 * sum(1 for r in g if r.get("verified")) / len(g) if g else None,
                 "verified runs, %", "Success rate by solver and attitude map", path)
    written.append(path)

    def reached(group):
        return [r["time_to_target_ms"] for r in group if r.get("time_to_target_ms") is not None]

    if any("time_to_target_ms" in r for r in rows):
        median_bars(reached, "ms to target cost (median)",
                    "Time to target by solver and attitude map", "time_to_target.png")

    path = os.path.join(args.out, "cost_vs_time.png")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    markers = "osD^v<>ph*"
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for s_index, s in enumerate(solvers):
        for m_index, m in enumerate(maps):
            group = [r for r in rows if r["solver"] == s and r["attitude_map"] == m
                     and r.get("solve_time_ms") and r.get("cost") is not None]
            for verified in (True, False):
                pts = [r for r in group if bool(r.get("verified")) == verified]
                if not pts:
                    continue
                colour = colours[s_index % len(colours)]
                ax.scatter([r["solve_time_ms"] for r in pts], [r["cost"] for r in pts],
                           marker=markers[m_index % len(markers)], s=30,
                           facecolors=colour if verified else "none", edgecolors=colour,
                           label="%s / %s" % (s, m) if verified or not any(
                               r.get("verified") for r in group) else None)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("solve time, ms")
    ax.set_ylabel("final cost (penalty objective)")
    ax.set_title("Cost against time (filled: verified)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    written.append(path)

    labels = ordered(settings_label(r) for r in rows)
    if len(labels) > 1:
        path = os.path.join(args.out, "by_setting.png")
        fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(labels) + 2), 4.2))
        for s in solvers:
            ys = []
            for label in labels:
                v = [per_piece(r) for r in rows if r["solver"] == s and settings_label(r) == label
                     and r.get("verified") and per_piece(r) is not None]
                ys.append(percentile(v, 0.5) if v else float("nan"))
            ax.plot(range(len(labels)), ys, marker="o", label=s)
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("solve time per piece, ms (median, verified)")
        ax.set_title("Time per piece by swept settings")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(path, dpi=150)
        plt.close(fig)
        written.append(path)

    for p in written:
        print("wrote", p)


if __name__ == "__main__":
    main()
