#!/usr/bin/env python3
"""Box plots of `kestrel compare` results: planning time and trajectory duration per planner; for a compare of
another slot, each of the slot's figures per variant over its flights."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def slot_plots(d, res):
    """One box per variant for each of the slot's figures, over the flights that measured it."""
    labels = [v["variant"] for v in res["variants"]]
    figures = [f for f in res["figures"] if f["key"] != "collisions"]
    fig, axes = plt.subplots(1, len(figures), figsize=(3.2 * len(figures), 4.5), squeeze=False)
    for ax, f in zip(axes[0], figures):
        data = [[r[f["key"]] for r in res["flights"] if r["variant"] == l and r[f["key"]] is not None] for l in labels]
        ax.boxplot([x or [0] for x in data], labels=labels, showfliers=True)
        ax.set_title(f["key"], fontsize=9)
        ax.set_ylabel(f["unit"])
        ax.tick_params(axis="x", rotation=30)
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{res.get('name', 'compare')}: the {res['slot']} slot, per flight")
    fig.tight_layout()
    out = os.path.join(d, "compare.png")
    fig.savefig(out, dpi=110)
    print(f"plots: {out}")


def main(d):
    with open(os.path.join(d, "compare.json")) as f:
        res = json.load(f)
    if res.get("slot", "planning") != "planning":
        slot_plots(d, res)
        return
    labels = [p["planner"] for p in res["planners"]]
    times = {l: [] for l in labels}
    maxrep = {l: [] for l in labels}
    dur = {l: [] for l in labels}
    for t in res["tasks"]:
        times[t["planner"]].extend(t["plan_times_ms"])
        if t["plan_times_ms"]:
            maxrep[t["planner"]].append(max(t["plan_times_ms"]))
        if t["success"]:
            dur[t["planner"]].append(t["duration_s"])
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, data, title, unit in ((axes[0], times, "planning time per plan", "ms"),
                                  (axes[1], maxrep, "maximum replanning time per task", "ms"),
                                  (axes[2], dur, "trajectory duration (successful tasks)", "s")):
        ax.boxplot([data[l] or [0] for l in labels], labels=labels, showfliers=True)
        ax.set_title(title)
        ax.set_ylabel(unit)
        if unit == "ms":
            ax.set_yscale("log")
        ax.tick_params(axis="x", rotation=30)
        ax.grid(True, lw=0.3)
    fig.suptitle(res.get("name", "compare"))
    fig.tight_layout()
    out = os.path.join(d, "compare.png")
    fig.savefig(out, dpi=110)
    print(f"plots: {out}")


if __name__ == "__main__":
    main(sys.argv[1])
