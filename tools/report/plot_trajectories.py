#!/usr/bin/env python3
"""Top-down plot of a reference and an (already aligned) estimated trajectory.

usage: plot_trajectories.py REFERENCE.tum ESTIMATE.tum OUT.png [TITLE]
Called by `kestrel eval-poses --plot`; both files are TUM ("t x y z qx qy qz qw").
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_tum(path):
    xs, ys = [], []
    with open(path) as f:
        for line in f:
            v = line.split()
            if len(v) == 8 and not line.startswith("#"):
                xs.append(float(v[1]))
                ys.append(float(v[2]))
    return xs, ys


def main(ref, est, out, title):
    rx, ry = read_tum(ref)
    ex, ey = read_tum(est)
    fig, ax = plt.subplots(figsize=(8, 7))
    ax.plot(rx, ry, "k-", lw=1.5, label="reference")
    ax.plot(ex, ey, "-", color="tab:orange", lw=1.0, label="estimate (SE(3) aligned)")
    if rx:
        ax.plot(rx[0], ry[0], "go", label="start")
        ax.plot(rx[-1], ry[-1], "rs", label="end")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else "")
