#!/usr/bin/env python3
"""Draws a run's learning curves from its metrics.csv (wire train calls it).

usage: plot_curve.py METRICS_CSV OUT_PNG

One panel per episode metric (return, rates, losses, ...), each episode as a
faint dot and the running mean over 1% of the run (at least 10 episodes) as a line.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SKIP = {"episode", "env_steps", "updates", "env_steps_per_s"}


def running_mean(v, w):
    out, s = [], 0.0
    for i, x in enumerate(v):
        s += x
        if i >= w:
            s -= v[i - w]
        out.append(s / min(i + 1, w))
    return out


def main():
    src, dst = sys.argv[1], sys.argv[2]
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_curve.py: {src} has no episodes yet", file=sys.stderr)
        return 0
    cols = [c for c in rows[0] if c not in SKIP]
    # Columns that never change (a metric no run of this env moves) are left out.
    cols = [c for c in cols if len({r[c] for r in rows}) > 1] or cols[:1]
    n = len(cols)
    ncol = min(3, n)
    nrow = (n + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.5 * ncol, 3 * nrow), squeeze=False)
    ep = [int(r["episode"]) for r in rows]
    w = max(10, len(rows) // 100)
    for k, c in enumerate(cols):
        ax = axes[k // ncol][k % ncol]
        v = [float(r[c]) for r in rows]
        ax.plot(ep, v, ".", ms=1, alpha=0.15, color="tab:blue")
        ax.plot(ep, running_mean(v, w), color="tab:blue", lw=1.5)
        ax.set_title(c)
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    fig.tight_layout()
    fig.savefig(dst, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
