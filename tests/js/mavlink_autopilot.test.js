// The mavlink hardware plugin against an autopilot stand-in written with
// node-mavlink (px4_standin.js), over loopback UDP: `kestrel run --realtime`
// flies the stand-in's vehicle with the paper pipeline's estimator,
// tracker and controller (the odometry reads the stand-in's position as SITL
// truth, the LiDAR half is the framework's test LiDAR).
//   1. take-off, hover, land: every frame decodes, the handshake runs in
//      PX4's order (setpoints, OFFBOARD, arm), setpoints at the control rate,
//      the climb reaches the take-off altitude and the vehicle lands disarmed;
//   2. the link cut in the air: Kestrel's autopilot_link failsafe, and the
//      stand-in's own offboard-loss landing;
//   3. the safety pilot's switch: Kestrel yields at once and says so.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { spawn } = require("node:child_process");
const { Px4StandIn, OFFBOARD } = require("./px4_standin");

const KESTREL = process.env.KESTREL;
const TEST_PLUGINS = process.env.KESTREL_TEST_PLUGIN_DIR;
if (!KESTREL || !fs.existsSync(KESTREL)) throw new Error("set KESTREL to the kestrel binary (CTest does)");
if (!TEST_PLUGINS) throw new Error("set KESTREL_TEST_PLUGIN_DIR to the test plugins' folder (CTest does)");

const made = [];
process.on("exit", () => {
  if (!process.env.KESTREL_KEEP_TMP) for (const d of made) fs.rmSync(d, { recursive: true, force: true });
});

function config(dir, port, tasks, extra = "") {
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
    hover_thrust: 0.45   # the user's guess (PX4's MPC_THR_HOVER); the stand-in's is 0.42
    override_channel: 7
    connect_timeout: 20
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

/** Runs kestrel against a fresh stand-in; `during(standin, kestrel)` may act on both. */
async function fly(name, tasks, during = async () => {}, extra = "") {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), `kestrel-mavlink-${name}-`));
  made.push(dir);
  const standin = new Px4StandIn();
  const port = await standin.listen();
  const out = path.join(dir, "run");
  const proc = spawn(KESTREL, ["run", config(dir, port, tasks, extra), "--realtime", "--quiet", "--no-report", "--out", out], {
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

/** Each thread of a process: its name and scheduling policy (0 SCHED_OTHER, 1 SCHED_FIFO), from /proc. */
function threads(pid) {
  const dir = `/proc/${pid}/task`;
  return fs.readdirSync(dir).map((tid) => {
    const name = fs.readFileSync(`${dir}/${tid}/comm`, "utf8").trim();
    const stat = fs.readFileSync(`${dir}/${tid}/stat`, "utf8");
    const fields = stat.slice(stat.lastIndexOf(")") + 2).split(" "); // fields from the 3rd on
    return { name, policy: Number(fields[41 - 3]) };
  });
}

test("take-off, hover and land on the stand-in: PX4's handshake order, the setpoint rate, a closed loop", async () => {
  let seen = null, locked = 0;
  const r = await fly("hover", ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 3}", "{type: land}"],
    async (s, proc) => {
      await waitUntil(() => s.armed && -s.p[2] > 1.0, "the take-off");
      seen = threads(proc.pid);
      locked = Number(/VmLck:\s+(\d+)/.exec(fs.readFileSync(`/proc/${proc.pid}/status`, "utf8"))[1]);
    });
  const { standin, summary } = r;
  assert.equal(standin.invalid(), 0, "frames node-mavlink could not split or checksum");
  const order = standin.events.map((e) => e.what).filter((w) => ["first_setpoint", "set_mode", "arm", "disarm"].includes(w));
  // Setpoints before OFFBOARD, OFFBOARD before arming (repeats allowed), a disarm at the end.
  const first = (w) => order.indexOf(w);
  assert.ok(first("first_setpoint") >= 0 && first("first_setpoint") < first("set_mode"), order.join(","));
  assert.ok(first("set_mode") < first("arm"), order.join(","));
  const modeReq = standin.events.find((e) => e.what === "set_mode");
  assert.equal(modeReq.main, 6, "OFFBOARD asked for");
  // The telemetry it asked for.
  const asked = standin.events.filter((e) => e.what === "set_message_interval").map((e) => Math.round(e.id));
  for (const id of [105, 31, 32, 1, 65]) assert.ok(asked.includes(id), `no SET_MESSAGE_INTERVAL for ${id}: ${asked}`);
  // The setpoint stream at the control rate (50 Hz), from the first setpoint to the disarm.
  const ts = standin.setpointTimes;
  const gaps = ts.slice(1).map((t, i) => t - ts[i]).sort((a, b) => a - b);
  const median = gaps[Math.floor(gaps.length / 2)];
  assert.ok(median > 0.015 && median < 0.025, `median setpoint period ${median} s`);
  assert.ok(gaps[Math.floor(gaps.length * 0.99)] < 0.25, `p99 setpoint gap ${gaps[Math.floor(gaps.length * 0.99)]} s`);
  // The loop closed: it climbed to the take-off altitude (1.5 m) and came down.
  assert.ok(standin.maxAltitude > 1.2 && standin.maxAltitude < 2.2, `max altitude ${standin.maxAltitude} m`);
  assert.ok(-standin.p[2] < 0.05, `ended at ${-standin.p[2]} m`);
  assert.equal(standin.armed, false, "disarmed at the end");
  assert.equal(r.code, 0, r.output);
  assert.equal(summary.success, true, JSON.stringify(summary.failure));
  assert.equal(summary.flight_controller.was_in_control, true);
  // The hover thrust was learnt: the stand-in's is 0.42, the guess 0.45.
  const report = summary.modules.hardware.vehicle;
  assert.ok(Math.abs(report.hover_thrust_estimate - 0.42) < 0.02, JSON.stringify(report));
  assert.ok(report.clock_rtt_ms < 10, `TIMESYNC round trip ${report.clock_rtt_ms} ms`);
  // The real-time executive: only the loop and its watchdog are SCHED_FIFO
  // (where the run may have it: root or CAP_SYS_NICE), its memory is locked.
  if (!/no real-time priority/.test(r.output)) {
    const fifo = seen.filter((th) => th.policy === 1).map((th) => th.name).sort();
    assert.deepEqual(fifo, ["kestrel-loop", "kestrel-watch"], JSON.stringify(seen));
    assert.ok(seen.some((th) => th.name === "kestrel-worker" && th.policy === 0), JSON.stringify(seen));
  }
  if (!/memory not locked/.test(r.output)) assert.ok(locked > 0, "VmLck");
  // The deployment figures, for the log (docs/mavlink.md quotes them).
  console.log(`control_jitter_us ${JSON.stringify(summary.control_jitter_us)} scan_to_command_ms ${JSON.stringify(summary.scan_to_command_ms)}`);
});

test("the link cut in the air: Kestrel's autopilot_link failsafe, the stand-in's own landing", async () => {
  const r = await fly("cut", ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 30}", "{type: land}"], async (s) => {
    await waitUntil(() => s.armed && -s.p[2] > 1.3, "the take-off");
    await new Promise((res) => setTimeout(res, 1000));
    s.cut = true; // both ways
    await new Promise((res) => setTimeout(res, 3000));
    s.cut = false;
  });
  const { standin, summary } = r;
  assert.ok(standin.events.some((e) => e.what === "offboard_lost"), "the stand-in saw its setpoints stop");
  // The IMU stops first (imu_timeout 0.2 s), the heartbeat after heartbeat_timeout: both land.
  const causes = summary.failsafes.map((f) => f.cause).join(" | ");
  assert.ok(summary.failsafes.some((f) => f.to === "land"), `failsafes: ${causes}`);
  const log = fs.readFileSync(path.join(r.out, "flight.jsonl"), "utf8");
  assert.match(log, /"ch":"flight_controller"[^\n]*"link_ok":false/, "the link's loss recorded");
  assert.match(r.output + log, /autopilot_link|no HEARTBEAT/, "the autopilot_link fault");
  // Back, the autopilot flies its own landing: Kestrel yields to it, and never fights it.
  assert.equal(summary.flight_mode, "pilot", JSON.stringify(summary.flight_modes));
  assert.equal(summary.success, false);
  assert.ok(-standin.p[2] < 0.05 && !standin.armed, "the stand-in landed and disarmed");
});

test("the safety pilot's switch: Kestrel yields at once and says so", async () => {
  let flipped = 0;
  const r = await fly("pilot", ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 30}", "{type: land}"], async (s) => {
    await waitUntil(() => s.armed && -s.p[2] > 1.3, "the take-off");
    s.rc7 = 2000; // the pilot's switch
    flipped = s.now();
    await waitUntil(() => s.sp && s.now() - s.sp.t > 0.5, "Kestrel's setpoints to stop", 5000);
    // The pilot lands it: PX4 in its own mode, then disarmed on the ground.
    s.mode = 3 << 16;
    s.p = [s.p[0], s.p[1], 0];
    s.v = [0, 0, 0];
    s.armed = false;
  });
  const { standin, summary } = r;
  const lastSetpoint = standin.setpointTimes[standin.setpointTimes.length - 1];
  assert.ok(lastSetpoint - flipped < 0.5, `setpoints went on ${lastSetpoint - flipped} s after the switch`);
  assert.equal(summary.flight_mode, "pilot");
  assert.match(summary.failure, /pilot took over: .*RC channel 7/);
  assert.match(r.output, /yields the vehicle/);
  assert.ok(standin.mode !== OFFBOARD);
});
