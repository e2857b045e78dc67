// The live operator console, driven by Foxglove's own client
// (@foxglove/ws-protocol): channels advertised, every schema decoded and
// checked against @foxglove/schemas, a goal pose flown to, invalid goals
// answered with a log message, hold / land commands obeyed.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const L = require("./lib");

const enc = new TextEncoder();
const dist = (a, b) => Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);

test("operator console: watch, place goals, get answers", async () => {
  const out = L.tmpdir("live");
  const run = L.startKestrel("live_operator.yaml", ["--live", "0", "--pace", "3", "--out", out]);
  try {
    const port = await Promise.race([run.port, run.exit.then(() => { throw new Error(run.output()); })]);
    const { client } = L.connect(port);

    const channels = await new Promise((resolve) => client.on("advertise", resolve));
    const advertised = Object.fromEntries(channels.map((c) => [c.topic, c.schemaName]));
    assert.deepEqual(advertised, L.CHANNELS, "advertised channels");
    for (const c of channels) assert.equal(c.encoding, "json");

    // Subscribe to everything; keep what arrives, decoded.
    const bySub = new Map();
    for (const c of channels) bySub.set(client.subscribe(c.id), c);
    const latest = {};
    const seen = {};
    const logs = [];
    const frames = new Set();
    const problems = [];
    client.on("message", ({ subscriptionId, data }) => {
      const ch = bySub.get(subscriptionId);
      const msg = L.decodeJson(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      if (ch.schemaName.startsWith("foxglove.") && !seen[ch.topic])
        problems.push(...L.foxgloveProblems(ch.schemaName, msg).map((p) => `${ch.topic}${p}`));
      seen[ch.topic] = (seen[ch.topic] || 0) + 1;
      latest[ch.topic] = msg;
      if (ch.topic === "/log") logs.push(msg.message);
      if (ch.topic === "/tf") frames.add(`${msg.parent_frame_id}->${msg.child_frame_id}`);
    });

    // Airborne and hovering, waiting for the operator.
    await L.waitFor(() => latest["/mission"] && latest["/mission"].phase.startsWith("hover 2/4") &&
                          latest["/pose"] && latest["/pose"].pose.position.z > 1.2, "the hover after take-off");
    await L.waitFor(() => latest["/map/obstacles"] && latest["/scan"], "a sweep and a map");
    assert.deepEqual(problems, [], "messages match Foxglove's schemas");
    assert.ok(frames.has("map->base_link") && frames.has("base_link->lidar"), `transforms: ${[...frames]}`);
    const scan = L.pointCloudPoints(latest["/scan"]);
    assert.ok(scan.length > 100 && scan.every((p) => p.every(Number.isFinite)), "scan points decode");
    const obstacles = L.pointCloudPoints(latest["/map/obstacles"]);
    assert.ok(obstacles.length > 0, "the map has obstacles");
    const fence = latest["/geofence"].entities[0].lines[0].points;
    assert.equal(fence.length, 24, "geofence: 12 edges");
    assert.equal(typeof latest["/estimator"].velocity.x, "number");
    assert.ok(latest["/flown_path"].poses.length > 0);

    const goalCh = client.advertise({ topic: "/goal", encoding: "json", schemaName: "foxglove.PoseInFrame" });
    const cmdCh = client.advertise({ topic: "/operator_command", encoding: "json", schemaName: "kestrel.OperatorCommand" });
    const sendGoal = (p) => client.sendMessage(goalCh, enc.encode(JSON.stringify({
      timestamp: { sec: 0, nsec: 0 }, frame_id: "map",
      pose: { position: p, orientation: { x: 0, y: 0, z: 0, w: 1 } } })));
    const answer = async (needle, what) => {
      const n0 = logs.length;
      return L.waitFor(() => logs.slice(n0).find((m) => m.includes(needle)), what);
    };

    // Invalid goals: each answered, none flown.
    sendGoal({ x: NaN, y: 0, z: 1.5 });  // JSON.stringify turns NaN into null
    await answer("not finite", "the rejection of a NaN goal");
    sendGoal({ x: 50, y: 0, z: 1.5 });
    await answer("outside the geofence", "the rejection of a goal outside the geofence");
    // Into an occupied voxel of the map the vehicle has now.
    const here = latest["/pose"].pose.position;
    const inFence = obstacles.filter(([x, y, z]) => Math.abs(x) < 11 && Math.abs(y) < 11 && z > 0.05 && z < 5 &&
                                                    Math.hypot(x - here.x, y - here.y) > 1.5);
    assert.ok(inFence.length > 0, "an obstacle inside the geofence to aim at");
    const [ox, oy, oz] = inFence.reduce((a, b) => (b[2] > a[2] ? b : a));
    sendGoal({ x: ox, y: oy, z: oz });
    await answer("inside an obstacle", "the rejection of a goal inside an obstacle");
    assert.ok(latest["/mission"].phase.startsWith("hover 2/"), "rejected goals leave the mission alone");

    // A valid goal: accepted, planned, flown to.
    const goal = { x: 3, y: 2, z: 1.8 };
    sendGoal(goal);
    await answer("goal accepted", "the goal's acceptance");
    await L.waitFor(() => latest["/planned_path"] && latest["/planned_path"].entities.length > 0, "a planned path");
    await L.waitFor(() => dist(latest["/pose"].pose.position, goal) < 0.35, "the vehicle at the goal");

    // Hold where it is, then land: the mission ends on the ground.
    client.sendMessage(cmdCh, enc.encode(JSON.stringify({ command: "hold" })));
    await answer("hold:", "the hold's acknowledgement");
    client.sendMessage(cmdCh, enc.encode(JSON.stringify({ command: "land" })));
    await answer("land:", "the land's acknowledgement");
    const { code } = await run.exit;
    const summary = JSON.parse(fs.readFileSync(path.join(out, "summary.json"), "utf8"));
    assert.equal(summary.collisions, 0);
    assert.ok(summary.tasks.some((t) => t.type === "land" && t.ok), "landed");
    assert.ok(code === 0 || code === 1, `kestrel exited normally (${code})`);
    for (const topic of Object.keys(L.CHANNELS)) assert.ok(seen[topic] > 0, `a message on ${topic}`);
    client.close();
  } finally {
    run.proc.kill("SIGKILL");
  }
});
