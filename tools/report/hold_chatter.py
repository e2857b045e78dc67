#!/usr/bin/env python3
"""Hold chatter of recorded flights: how much the vehicle and its commands move
while the mission holds it at one waypoint (issue 29: does the controller fly
the estimate's noise?).

Usage: hold_chatter.py FLIGHT_DIR [FLIGHT_DIR ...]

A hold is a run of 10 Hz waypoints that stay within 1 mm of each other, from
one second after the vehicle first comes within 0.1 m of the waypoint to the
run's end, if that leaves at least 2 s. Over all holds of a
flight it prints:
  tilt_cmd_rms   RMS of the commanded roll and pitch about their hold mean (deg)
  tilt_step_rms  RMS change of the commanded roll and pitch from one 50 Hz command to the next (deg)
  speed_rms      RMS of the true horizontal speed (m/s)
  position_rms   RMS of the true horizontal distance to the held waypoint (m)
"""
import json
import math
import os
import sys


def holds(waypoints, truth, min_len=2.0, settle=1.0, arrived=0.1):
    """(t_from, t_to, position) of every hold."""
    out, start = [], 0
    for i in range(1, len(waypoints) + 1):
        if i < len(waypoints) and math.dist(waypoints[i][1], waypoints[start][1]) < 1e-3:
            continue
        t0, t1, goal = waypoints[start][0], waypoints[i - 1][0], waypoints[start][1]
        there = next((t for t, p, _ in truth if t0 <= t <= t1 and math.dist(p, goal) < arrived), None)
        if there is not None and t1 - (there + settle) >= min_len:
            out.append((there + settle, t1, goal))
        start = i
    return out


def chatter(path):
    waypoints, commands, truth = [], [], []
    with open(os.path.join(path, "flight.jsonl")) as f:
        for line in f:
            d = json.loads(line)
            ch = d.get("ch")
            if ch == "waypoint":
                waypoints.append((d["t"], d["p"]))
            elif ch == "command":
                commands.append((d["t"], d["roll"], d["pitch"]))
            elif ch == "truth":
                truth.append((d["t"], d["p"], d["v"]))
    spans = holds(waypoints, truth)
    inside = lambda t: next((h for h in spans if h[0] <= t <= h[1]), None)
    dev, steps, speed, pos = [], [], [], []
    for h in spans:
        cmd = [c for c in commands if h[0] <= c[0] <= h[1]]
        if len(cmd) < 2:
            continue
        mr = sum(c[1] for c in cmd) / len(cmd)
        mp = sum(c[2] for c in cmd) / len(cmd)
        dev += [(c[1] - mr) ** 2 + (c[2] - mp) ** 2 for c in cmd]
        steps += [(b[1] - a[1]) ** 2 + (b[2] - a[2]) ** 2 for a, b in zip(cmd, cmd[1:])]
    for t, p, v in truth:
        h = inside(t)
        if h is None:
            continue
        speed.append(v[0] ** 2 + v[1] ** 2)
        pos.append((p[0] - h[2][0]) ** 2 + (p[1] - h[2][1]) ** 2)
    rms = lambda xs: math.sqrt(sum(xs) / len(xs)) if xs else float("nan")
    return {"holds": len(spans), "hold_s": sum(h[1] - h[0] for h in spans),
            "tilt_cmd_rms": math.degrees(rms(dev)), "tilt_step_rms": math.degrees(rms(steps)),
            "speed_rms": rms(speed), "position_rms": rms(pos)}


def main(paths):
    if not paths:
        sys.exit(__doc__)
    print(f"{'flight':40s} {'holds':>5s} {'hold_s':>7s} {'tilt_cmd_rms':>12s} {'tilt_step_rms':>13s} "
          f"{'speed_rms':>9s} {'position_rms':>12s}")
    for p in paths:
        c = chatter(p)
        print(f"{p[-40:]:40s} {c['holds']:5d} {c['hold_s']:7.1f} {c['tilt_cmd_rms']:12.3f} {c['tilt_step_rms']:13.4f} "
              f"{c['speed_rms']:9.4f} {c['position_rms']:12.4f}")


if __name__ == "__main__":
    main(sys.argv[1:])
