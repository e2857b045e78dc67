// Flying `kestrel run --realtime` against an autopilot stand-in
// (px4_standin.js, ardupilot_standin.js) over loopback UDP, with the paper
// pipeline's estimator, tracker and controller (the odometry reads the
// stand-in's position as SITL truth, the LiDAR half is the framework's test
// LiDAR): what the mavlink_autopilot and mavlink_ardupilot tests share.
"use strict";
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { spawn } = require("node:child_process");

const KESTREL = process.env.KESTREL;
const TEST_PLUGINS = process.env.KESTREL_TEST_PLUGIN_DIR;
if (!KESTREL || !fs.existsSync(KESTREL)) throw new Error("set KESTREL to the kestrel binary (CTest does)");
if (!TEST_PLUGINS) throw new Error("set KESTREL_TEST_PLUGIN_DIR to the test plugins' folder (CTest does)");

const made = [];
process.on("exit", () => {
  if (!process.env.KESTREL_KEEP_TMP) for (const d of made) fs.rmSync(d, { recursive: true, force: true });
});

/** The vehicle file; `hardware` is extra lines for the mavlink plugin's params. */
function config(dir, port, tasks, { extra = "", hardware = "" } = {}) {
  const file = path.join(dir, "vehicle.yaml");
  fs.writeFileSync(
    file,
    `name: mavlink_standin
seed: 1
plugin_paths: [${TEST_PLUGINS}]
rates: {scan: 10, imu: 100, estimator: 50, planner: 1, tracker: 10, controller: 50}
hardware:
  plugin: mavlink
  params:
    connection: udpout://127.0.0.1:${port}
    sitl_truth: true
    hover_thrust: 0.45   # the user's guess (PX4's MPC_THR_HOVER, ArduPilot's MOT_THST_HOVER); the stand-in's is 0.42
    override_channel: 7
    connect_timeout: 20
${hardware}
lidar:
  plugin: testbed
odometry: {plugin: ground_truth, latency: 0.05}
mapping: {plugin: voxel_window, params: {resolution: 0.25}}
estimation: {plugin: eskf}
tracking: {plugin: waypoint_sampler}
planning: {plugin: lattice}
control: {plugin: time_optimal}
recorder: {scan_decimation: 10}
${extra}
mission:
  name: standin
  max_time: 90
  tasks:
${tasks.map((t) => "    - " + t).join("\n")}
`,
  );
  return file;
}

/**
 * Runs kestrel against `standin` (listening already or not); `during(standin,
 * kestrel)` may act on both. `options`: config()'s extra and hardware lines.
 */
async function fly(name, standin, tasks, during = async () => {}, options = {}) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), `kestrel-mavlink-${name}-`));
  made.push(dir);
  const port = await standin.listen();
  const out = path.join(dir, "run");
  const proc = spawn(KESTREL, ["run", config(dir, port, tasks, options), "--realtime", "--quiet", "--no-report", "--out", out], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  let output = "";
  proc.stdout.on("data", (d) => (output += d));
  proc.stderr.on("data", (d) => (output += d));
  const exit = new Promise((resolve) => proc.on("exit", (code, signal) => resolve({ code, signal })));
  const killer = setTimeout(() => proc.kill("SIGKILL"), 150000); // only a hung test
  try {
    await during(standin, proc);
    const { code, signal } = await exit;
    const summaryFile = path.join(out, "summary.json");
    assert.ok(fs.existsSync(summaryFile), `no summary.json (exit ${code} ${signal}):\n${output}`);
    return { standin, code, signal, output, summary: JSON.parse(fs.readFileSync(summaryFile, "utf8")), out };
  } finally {
    clearTimeout(killer);
    standin.close();
  }
}

const waitUntil = async (cond, what, limitMs = 60000) => {
  const t0 = Date.now();
  while (!cond()) {
    if (Date.now() - t0 > limitMs) throw new Error(`gave up waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 20));
  }
};

/** The setpoint stream's gaps (s), sorted, with its median and 99th percentile. */
function setpointGaps(times) {
  const gaps = times.slice(1).map((t, i) => t - times[i]).sort((a, b) => a - b);
  return { gaps, median: gaps[Math.floor(gaps.length / 2)], p99: gaps[Math.floor(gaps.length * 0.99)] };
}

/**
 * What every take-off, hover and land flight must show: the telemetry asked
 * for, the setpoint stream at the control rate (50 Hz), the climb to the
 * take-off altitude (1.5 m), the landing disarmed, success, and the hover
 * thrust learnt (the stand-in's 0.42 from a guess of 0.45). Returns the
 * stream's figures and the plugin's report.
 */
function checkHoverFlight(r) {
  const { standin, summary } = r;
  const asked = standin.events.filter((e) => e.what === "set_message_interval").map((e) => Math.round(e.id));
  for (const id of [105, 31, 32, 1, 65]) assert.ok(asked.includes(id), `no SET_MESSAGE_INTERVAL for ${id}: ${asked}`);
  const { median, p99 } = setpointGaps(standin.setpointTimes);
  assert.ok(median > 0.015 && median < 0.025, `median setpoint period ${median} s`);
  assert.ok(p99 < 0.25, `p99 setpoint gap ${p99} s`);
  assert.ok(standin.maxAltitude > 1.2 && standin.maxAltitude < 2.2, `max altitude ${standin.maxAltitude} m`);
  assert.ok(-standin.p[2] < 0.05, `ended at ${-standin.p[2]} m`);
  assert.equal(standin.armed, false, "disarmed at the end");
  assert.equal(r.code, 0, r.output);
  assert.equal(summary.success, true, JSON.stringify(summary.failure));
  assert.equal(summary.flight_controller.was_in_control, true);
  const report = summary.modules.hardware.vehicle;
  assert.ok(Math.abs(report.hover_thrust_estimate - 0.42) < 0.02, JSON.stringify(report));
  return { median, p99, report };
}

module.exports = { fly, waitUntil, setpointGaps, checkHoverFlight };
