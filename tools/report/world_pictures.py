#!/usr/bin/env python3
"""Pictures for docs/simulator.md: PPM views to PNG, and a scan through smoke.

usage: world_pictures.py view IN.ppm OUT.png TITLE
       world_pictures.py scans CLEAR.csv SMOKE.csv OUT.png TITLE
(tools/report/world_pictures.sh makes the inputs with build/bin/world_picture.)
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    return np.frombuffer(parts[4][: w * h * 3], dtype=np.uint8).reshape(h, w, 3)


def view(src, out, title):
    img = read_ppm(src)
    fig = plt.figure(figsize=(img.shape[1] / 100, img.shape[0] / 100 + 0.3), dpi=100)
    ax = fig.add_axes([0, 0, 1, img.shape[0] / (img.shape[0] + 30)])
    ax.imshow(img)
    ax.axis("off")
    fig.suptitle(title, fontsize=10, y=0.995)
    fig.savefig(out)


def read_csv(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def scans(clear, smoke, out, title):
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), dpi=100, sharex=True, sharey=True)
    for ax, path, name in ((axes[0], clear, "no smoke"), (axes[1], smoke, "through the smoke")):
        p = read_csv(path)
        sel = np.abs(p[:, 2]) < 6
        ax.scatter(p[sel, 0], p[sel, 1], s=0.3, c=p[sel, 2], cmap="viridis", vmin=-2, vmax=6, linewidths=0)
        ax.set_title(f"{name}: {len(p)} returns", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m, sensor)")
    axes[0].set_ylabel("y (m, sensor)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out)


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "view":
        view(*sys.argv[2:])
    elif len(sys.argv) == 6 and sys.argv[1] == "scans":
        scans(*sys.argv[2:])
    else:
        sys.exit(__doc__)
