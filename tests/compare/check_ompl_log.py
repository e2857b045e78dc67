#!/usr/bin/env python3
"""A real `kestrel compare` writes OMPL benchmark logs that OMPL's own
ompl_benchmark_statistics (Debian's ompl-demos) turns into its database, and
that database holds every planner, every run and every property, with the
compare's own figures.

Usage: check_ompl_log.py KESTREL CONFIG WORKDIR
"""
import csv
import json
import math
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

PROPERTIES = ["time", "cpu_time", "first_plan_time", "max_replanning_time", "max_replanning_cpu_time", "plans",
              "expansions", "solved", "status", "solution_length", "trajectory_duration", "control_cost",
              "solution_clearance", "max_speed", "seed", "goal"]
SOLVED_ONLY = ["solution_length", "trajectory_duration", "control_cost", "solution_clearance", "max_speed"]
STATUS = {"exact": 6, "invalid_goal": 2}  # OMPL's PlannerStatus values


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    kestrel, config, work = sys.argv[1], sys.argv[2], Path(sys.argv[3])
    tool = shutil.which("ompl_benchmark_statistics")
    if not tool:
        fail("ompl_benchmark_statistics not found: install Debian's ompl-demos (tools/setup.sh)")
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    out = work / "out"
    r = subprocess.run([kestrel, "compare", config, "--out", str(out), "--no-plots"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"kestrel compare exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    logs = sorted((out / "ompl").glob("*.log"))
    if [p.name for p in logs] != ["indoor_gate_in.log", "out_of_bounds.log"]:
        fail(f"expected one log per problem, got {[p.name for p in logs]}")
    db = work / "benchmark.db"
    r = subprocess.run([tool, *map(str, logs), "-d", str(db)], capture_output=True, text=True, cwd=work)
    if r.returncode != 0:
        fail(f"ompl_benchmark_statistics refused the logs:\n{r.stdout}\n{r.stderr}")

    compare = json.loads((out / "compare.json").read_text())
    tasks = compare["tasks"]
    planners = [p["planner"] for p in compare["planners"]]
    with open(out / "compare.csv") as f:
        rows = list(csv.DictReader(f))
    conn = sqlite3.connect(db)
    conn.row_factory = sqlite3.Row

    experiments = {r["name"]: r["id"] for r in conn.execute("select id, name from experiments")}
    if set(experiments) != {"small_compare.indoor_gate_in", "small_compare.out_of_bounds"}:
        fail(f"experiments in the database: {sorted(experiments)}")
    names = {r["id"]: r["name"] for r in conn.execute("select id, name from plannerConfigs")}
    if sorted(set(names.values())) != sorted(planners):
        fail(f"planners in the database {sorted(names.values())}, in the compare {planners}")
    columns = {r["name"] for r in conn.execute("pragma table_info(runs)")}
    missing = [p for p in PROPERTIES if p not in columns]
    if missing:
        fail(f"run properties missing from the database: {missing}")
    runs = conn.execute("select runs.*, experiments.name as experiment from runs "
                        "join experiments on runs.experimentid = experiments.id").fetchall()
    if len(runs) != len(tasks):
        fail(f"{len(runs)} runs in the database for {len(tasks)} tasks in the compare")
    enums = [r["description"] for r in conn.execute("select description from enums where name = 'status' order by value")]
    if enums[STATUS["exact"]] != "Exact solution" or enums[STATUS["invalid_goal"]] != "Invalid goal":
        fail(f"the status enum is not OMPL's: {enums}")

    # Every task is one run, with the compare's own figures.
    by_key = {(r["experiment"].split(".", 1)[1], names[r["plannerid"]], r["seed"], r["goal"]): r for r in runs}
    for t, row in zip(tasks, rows):
        key = (t["problem"], t["planner"], t["seed"], t["goal"])
        run = by_key.get(key)
        if run is None:
            fail(f"no run for task {key}")
        if bool(run["solved"]) != t["success"]:
            fail(f"{key}: solved {run['solved']}, the compare says {t['success']}")
        max_ms = max(t["plan_times_ms"])
        if not math.isclose(run["max_replanning_time"] * 1e3, max_ms, rel_tol=1e-9):
            fail(f"{key}: max replanning time {run['max_replanning_time']} s, compare {max_ms} ms")
        if not math.isclose(run["time"] * 1e3, sum(t["plan_times_ms"]), rel_tol=1e-9):
            fail(f"{key}: time {run['time']} s is not the sum of the plans' {sum(t['plan_times_ms'])} ms")
        if not math.isclose(run["cpu_time"] * 1e3, sum(t["plan_cpu_ms"]), rel_tol=1e-9) or run["cpu_time"] <= 0:
            fail(f"{key}: cpu time {run['cpu_time']} s, compare {sum(t['plan_cpu_ms'])} ms")
        if run["plans"] != int(row["plans"]):
            fail(f"{key}: {run['plans']} plans, compare.csv {row['plans']}")
        if t["success"]:
            if run["status"] != STATUS["exact"] or any(run[p] is None for p in SOLVED_ONLY):
                fail(f"{key}: a solved run without status 6 or its solution properties: {dict(run)}")
            if not math.isclose(run["trajectory_duration"], t["duration_s"], rel_tol=1e-9):
                fail(f"{key}: trajectory duration {run['trajectory_duration']}, compare {t['duration_s']}")
        else:
            # As OMPL records an unsolved run: solved 0, its status, no solution properties.
            if any(run[p] is not None for p in SOLVED_ONLY):
                fail(f"{key}: a failed run with solution properties: {dict(run)}")
            if t["problem"] == "out_of_bounds" and run["status"] != STATUS["invalid_goal"]:
                fail(f"{key}: a goal outside the world is status {run['status']}, not Invalid goal")
    solved = sum(1 for r in runs if r["solved"])
    if solved == 0 or solved == len(runs):
        fail(f"{solved} of {len(runs)} runs solved: the test needs both kinds")
    print(f"OMPL database: {len(experiments)} experiments, {len(names)} planner configs, {len(runs)} runs "
          f"({solved} solved), {len(PROPERTIES)} properties each: ok")


if __name__ == "__main__":
    main()
