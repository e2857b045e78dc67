#!/usr/bin/env python3
"""Flight report: PNG plots and one offline HTML page from a Kestrel flight recording.

Usage: kestrel_report.py DIR        (DIR holds flight.jsonl and summary.json)

Plots (matplotlib, Agg): the top-down trajectory coloured by time over the
obstacle map with the planned trajectory and its 1 m tunnel (the paper's
tracking figure); the replanned trajectories around a moving actor of the
world (needs python3-yaml to read the world file); estimated against true velocity
per axis; odometry against ground truth; planning times; failsafe events.
"""
import html
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402


def load(dir_):
    ch = {}
    path = os.path.join(dir_, "flight.jsonl")
    with open(path) as f:
        for n, line in enumerate(f, 1):
            try:
                j = json.loads(line)
            except json.JSONDecodeError:
                continue  # a torn last line of a crashed run
            ch.setdefault(j.get("ch", "?"), []).append(j)
    timing = []
    tpath = os.path.join(dir_, "timing.jsonl")
    if os.path.exists(tpath):
        with open(tpath) as f:
            for line in f:
                try:
                    timing.append(json.loads(line))
                except json.JSONDecodeError:
                    pass
    summary = {}
    spath = os.path.join(dir_, "summary.json")
    if os.path.exists(spath):
        with open(spath) as f:
            summary = json.load(f)
    return ch, timing, summary


def col(rows, key, i=None):
    if i is None:
        return [r[key] for r in rows if r.get(key) is not None]
    return [r[key][i] for r in rows if r.get(key) is not None and r[key][i] is not None]


def mapped_obstacles(ch):
    """Every obstacle cell the map held during the flight: the union of the
    recorded map snapshots (every 5 s). The voxel window forgets what the
    vehicle left behind, so the last snapshot alone shows only where the
    flight ended (outside the hall, for indoor_gate). Returns the cells and
    how many snapshots they came from."""
    seen, pts = set(), []
    records = [m for m in ch.get("map", []) if m.get("centres")]
    for m in records:
        for c in m["centres"]:
            key = (round(c[0], 2), round(c[1], 2), round(c[2], 2))
            if key not in seen:
                seen.add(key)
                pts.append(c)
    return pts, len(records)


def plot_topdown(ch, out, notes):
    truth = ch.get("truth") or ch.get("state", [])
    if not truth:
        return None
    fig, ax = plt.subplots(figsize=(8, 7))
    obs, snapshots = mapped_obstacles(ch)
    notes.append(f"obstacles: {len(obs)} cells mapped (union of {snapshots} map snapshots)")
    if obs:
        # The floor is occupied too; from above it would hide every obstacle.
        # Its level is the most common height (the lowest cell is range noise
        # below the ground, and the ground spans two voxel layers).
        levels = {}
        for p in obs:
            levels[round(p[2], 2)] = levels.get(round(p[2], 2), 0) + 1
        floor = max(levels, key=levels.get)
        # Up to 1 m above the highest point flown: the ceilings of the halls
        # flown through would hide their walls.
        top = max(col(truth, "p", 2)) + 1.0
        obs = [p for p in obs if floor + 0.4 < p[2] <= top]
        ax.scatter([p[0] for p in obs], [p[1] for p in obs], s=1, c="0.6",
                   label=f"obstacles from the floor to {top:.1f} m (every map snapshot)")
    plans = [p for p in ch.get("plan", []) if p.get("points")]
    for p in plans:
        xs, ys = [q[0] for q in p["points"]], [q[1] for q in p["points"]]
        ax.plot(xs, ys, color="0.3", lw=2.0, alpha=0.08, solid_capstyle="round")
    for p in plans:
        xs, ys = [q[0] for q in p["points"]], [q[1] for q in p["points"]]
        ax.plot(xs, ys, color="tab:blue", lw=0.5, alpha=0.5)
    wp = ch.get("waypoint", [])
    if wp:
        ax.plot(col(wp, "p", 0), col(wp, "p", 1), color="k", lw=0.8, label="waypoints")
    x, y, t = col(truth, "p", 0), col(truth, "p", 1), col(truth, "t")
    segs = [[(x[i], y[i]), (x[i + 1], y[i + 1])] for i in range(len(x) - 1)]
    lc = LineCollection(segs, cmap="viridis", linewidths=2.0)
    lc.set_array(t[:-1] if len(t) > 1 else t)
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, label="time [s]")
    # The tracking tunnel: 1 m around the waypoints sampled from the planned trajectory (the paper's Fig. 10).
    from matplotlib.patches import Circle

    for w in wp[::3]:
        if w.get("status") in ("tracking", "waiting", "finished"):
            ax.add_patch(Circle((w["p"][0], w["p"][1]), 1.0, color="0.85", alpha=0.35, lw=0, zorder=0))
    ax.set_aspect("equal")
    # Zoom to the flight, with room around it for the obstacles that mattered.
    margin = 6.0
    ax.set_xlim(min(x) - margin, max(x) + margin)
    ax.set_ylim(min(y) - margin, max(y) + margin)
    ax.grid(True, which="both", lw=0.3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("Flight from above (colour: time), plans (blue), 1 m tunnel (grey)")
    ax.legend(loc="best", fontsize=8)
    f = os.path.join(out, "topdown.png")
    fig.savefig(f, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return f


def world_actors(ch):
    """The moving actors of the flown world (its YAML file, named in the
    recording's meta line), or [] when there are none or it cannot be read."""
    meta = (ch.get("meta") or [{}])[0]
    path = meta.get("world")
    if not path or not os.path.exists(path):
        return []
    try:
        import yaml  # python3-yaml

        with open(path) as f:
            world = yaml.safe_load(f) or {}
    except Exception:  # no PyYAML, or a world the simulator reads but PyYAML does not
        return []
    actors = []
    for a in world.get("actors") or []:
        wps = [(float(w["t"]), [float(v) for v in w["position"]]) for w in a.get("waypoints") or []]
        if wps:
            actors.append({"name": a.get("name", "actor"), "radius": float(a.get("radius", 0.3)),
                           "height": float(a.get("height", 1.8)), "waypoints": wps})
    return actors


def plot_replanning(ch, out):
    """The plans made while a moving actor (the person stepping into the
    doorway) was about, coloured by time, with the actor where it stood and
    the flown path: the paper's replanning figure."""
    actors = world_actors(ch)
    plans = [p for p in ch.get("plan", []) if p.get("points")]
    truth = ch.get("truth", [])
    if not actors or not plans:
        return None
    fig, (top, side) = plt.subplots(2, 1, figsize=(9, 8))
    t0 = min(w[0] for a in actors for w in a["waypoints"])
    t1 = max(w[0] for a in actors for w in a["waypoints"])
    near = []
    for a in actors:
        wps = a["waypoints"]
        top.plot([w[1][0] for w in wps], [w[1][1] for w in wps], "--", color="tab:red", lw=1.0)
        # Where it stands: two waypoints at one place (else every waypoint).
        stands = [w[1] for w, v in zip(wps, wps[1:]) if w[1] == v[1]] or [w[1] for w in wps]
        for x, y, _z in stands:
            near.append((x, y))
            top.add_patch(plt.Circle((x, y), a["radius"], color="tab:red", alpha=0.5, lw=0))
            side.add_patch(plt.Rectangle((x - a["radius"], 0.0), 2 * a["radius"], a["height"], color="tab:red",
                                         alpha=0.5, lw=0))
    cx = sum(p[0] for p in near) / len(near)
    cy = sum(p[1] for p in near) / len(near)
    cmap = plt.get_cmap("viridis")
    shown = [p for p in plans if t0 <= p["t"] <= t1 and
             any(math.hypot(q[0] - cx, q[1] - cy) < 8.0 for q in p["points"])]
    for p in shown:
        c = cmap((p["t"] - t0) / max(1e-9, t1 - t0))
        xs, ys, zs = [q[0] for q in p["points"]], [q[1] for q in p["points"]], [q[2] for q in p["points"]]
        top.plot(xs, ys, color=c, lw=1.0)
        side.plot(xs, zs, color=c, lw=1.0)
    if truth:
        seg = [r for r in truth if t0 <= r["t"] <= t1]
        top.plot(col(seg, "p", 0), col(seg, "p", 1), color="k", lw=1.5, label="flown")
        side.plot(col(seg, "p", 0), col(seg, "p", 2), color="k", lw=1.5, label="flown")
    for ax in (top, side):
        ax.set_xlim(cx - 8, cx + 8)
        ax.grid(True, lw=0.3)
    top.set_ylim(cy - 5, cy + 5)
    top.set_aspect("equal")
    side.set_ylim(0, 6)
    side.set_aspect("equal")
    top.set_ylabel("y [m]")
    side.set_ylabel("z [m]")
    side.set_xlabel("x [m]")
    side.legend(loc="upper left", fontsize=8)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(t0, t1))
    fig.colorbar(sm, ax=[top, side], label="plan made at [s]")
    top.set_title(f"Replanning around the moving {actors[0]['name']} (red: where it stands, dashed: its walk): "
                  f"{len(shown)} plans")
    f = os.path.join(out, "replanning.png")
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f


def plot_velocity(ch, out):
    st, tr = ch.get("state", []), ch.get("truth", [])
    if not st:
        return None
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for i, name in enumerate("xyz"):
        axes[i].plot(col(st, "t"), col(st, "v", i), lw=1, label="estimated")
        if tr:
            axes[i].plot(col(tr, "t"), col(tr, "v", i), lw=1, ls="--", label="true")
        axes[i].set_ylabel(f"v_{name} [m/s]")
        axes[i].grid(True, lw=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle("Estimated against true velocity per axis (the paper's Fig. 6)")
    f = os.path.join(out, "velocity.png")
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f


def plot_odometry(ch, out):
    od, tr = ch.get("odometry", []), ch.get("truth", [])
    if not od:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    axes[0].plot(col(od, "p", 0), col(od, "p", 1), lw=1.5, label="odometry")
    if tr:
        axes[0].plot(col(tr, "p", 0), col(tr, "p", 1), lw=1, ls="--", label="ground truth")
    axes[0].set_aspect("equal")
    axes[0].grid(True, lw=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("Odometry against ground truth, from above")
    if tr:
        tt = col(tr, "t")
        import bisect

        err_t, err = [], []
        for o in od:
            k = bisect.bisect_left(tt, o["t"])
            if 0 <= k < len(tr):
                p, q = o["p"], tr[k]["p"]
                err_t.append(o["t"])
                err.append(math.dist(p, q))
        axes[1].plot(err_t, err, lw=1)
        axes[1].set_xlabel("time [s]")
        axes[1].set_ylabel("position error [m]")
        axes[1].grid(True, lw=0.3)
        axes[1].set_title("Odometry position error")
    f = os.path.join(out, "odometry.png")
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f


def plot_planning(ch, timing, out):
    pt = [r for r in timing if r.get("ch") == "plan"]
    if not pt:
        return None
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot([r["t"] for r in pt], [1000 * r["plan_time_s"] for r in pt], "o-", ms=3, lw=0.8)
    bad = [p for p in ch.get("plan", []) if p.get("status") not in ("exact_solution", "approximate_solution")]
    for p in bad:
        ax.axvline(p["t"], color="tab:red", lw=0.8, alpha=0.6)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("planning time [ms]")
    ax.grid(True, lw=0.3)
    ax.set_title("Planning times (red: failed plans)")
    f = os.path.join(out, "planning.png")
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f


def plot_events(ch, out):
    ev, wp = ch.get("failsafe", []), ch.get("waypoint", [])
    fig, ax = plt.subplots(figsize=(9, 2.2))
    phases = []
    for w in wp:
        if not phases or phases[-1][1] != w.get("phase"):
            phases.append((w["t"], w.get("phase")))
    for i, (t0, name) in enumerate(phases):
        t1 = phases[i + 1][0] if i + 1 < len(phases) else (wp[-1]["t"] if wp else t0 + 1)
        ax.barh(0, t1 - t0, left=t0, height=0.5, color=plt.cm.tab20(i % 20), edgecolor="k", lw=0.3)
        ax.text((t0 + t1) / 2, 0, str(name), ha="center", va="center", fontsize=6, rotation=90)
    for e in ev:
        ax.axvline(e["t"], color="tab:red", lw=1.2)
        ax.text(e["t"], 0.4, f"{e['from']}→{e['to']}", color="tab:red", fontsize=7, rotation=30)
    ax.set_yticks([])
    ax.set_xlabel("time [s]")
    ax.set_title("Mission phases and failsafe events")
    f = os.path.join(out, "events.png")
    fig.savefig(f, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return f


def write_html(dir_, summary, images, events):
    rows = "".join(
        f"<tr><td>{html.escape(str(k))}</td><td>{html.escape(json.dumps(v) if isinstance(v, (dict, list)) else str(v))}</td></tr>"
        for k, v in summary.items()
        if k not in ("modules", "tasks", "failsafes")
    )
    tasks = "".join(
        f"<tr><td>{html.escape(t.get('type', ''))}</td><td>{'ok' if t.get('ok') else 'FAILED'}</td>"
        f"<td>{t.get('t_start', '')}</td><td>{t.get('t_end', '')}</td><td>{html.escape(t.get('reason', ''))}</td></tr>"
        for t in summary.get("tasks", [])
    )
    evs = "".join(
        f"<li>t={e['t']:.2f} s: {html.escape(e['from'])} → {html.escape(e['to'])}: {html.escape(e['cause'])}</li>"
        for e in events
    ) or "<li>none</li>"
    imgs = "".join(f'<figure><img src="{os.path.basename(i)}" style="max-width:100%"></figure>' for i in images if i)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>Kestrel flight report</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}} td{{padding:2px 8px;border-bottom:1px solid #ddd}}</style>
</head><body><h1>Kestrel flight: {html.escape(str(summary.get('mission', '')))}</h1>
<p><b>{'SUCCESS' if summary.get('success') else 'FAILED: ' + html.escape(str(summary.get('failure', '')))}</b></p>
<h2>Summary</h2><table>{rows}</table><h2>Tasks</h2><table>{tasks}</table>
<h2>Failsafe events</h2><ul>{evs}</ul><h2>Plots</h2>{imgs}</body></html>"""
    f = os.path.join(dir_, "report.html")
    with open(f, "w") as fh:
        fh.write(page)
    return f


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = argv[1]
    if not os.path.exists(os.path.join(d, "flight.jsonl")):
        print(f"kestrel report: {d}/flight.jsonl does not exist: not a flight recording", file=sys.stderr)
        return 1
    ch, timing, summary = load(d)
    notes = []
    images = [plot_topdown(ch, d, notes), plot_replanning(ch, d), plot_velocity(ch, d), plot_odometry(ch, d),
              plot_planning(ch, timing, d), plot_events(ch, d)]
    page = write_html(d, summary, images, ch.get("failsafe", []))
    print(f"report: {page} ({sum(1 for i in images if i)} plots{''.join('; ' + n for n in notes)})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
