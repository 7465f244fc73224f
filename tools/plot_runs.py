#!/usr/bin/env python3
"""Learning curves of several runs in one figure, beside baselines.

usage: plot_runs.py OUT_PNG METRIC RUN_DIR... [--baseline NAME=VALUE]... [--title T]

Each run's metrics.csv gives a running mean (1,000 episodes, or 2% of the run
if shorter) of METRIC against the episode; each baseline is a horizontal line.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_curve import running_mean  # noqa: E402  (beside this file)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("metric")
    p.add_argument("runs", nargs="+")
    p.add_argument("--baseline", action="append", default=[])
    p.add_argument("--title", default="")
    a = p.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4))
    for run in a.runs:
        with open(os.path.join(run, "metrics.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        ep = [int(r["episode"]) for r in rows]
        v = [float(r[a.metric]) for r in rows]
        w = min(1000, max(10, len(v) // 50))
        ax.plot(ep, running_mean(v, w), lw=1.5, label=os.path.basename(os.path.normpath(run)))
    for b in a.baseline:
        name, value = b.split("=")
        ax.axhline(float(value), ls="--", color="grey", lw=1)
        ax.text(0, float(value), " " + name, va="bottom", color="grey")
    ax.set_xlabel("episode")
    ax.set_ylabel(a.metric + " (running mean)")
    if a.title:
        ax.set_title(a.title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)


if __name__ == "__main__":
    main()
