// The mavlink hardware plugin against a PX4 stand-in written with
// node-mavlink (px4_standin.js): `kestrel run --realtime` flies its vehicle
// over loopback UDP (standin_flight.js; ArduPilot's: mavlink_ardupilot.test.js).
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
const path = require("node:path");
const { Px4StandIn, OFFBOARD } = require("./px4_standin");
const { fly, waitUntil, checkHoverFlight } = require("./standin_flight");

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
  const r = await fly("hover", new Px4StandIn(), ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 3}", "{type: land}"],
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
  // The telemetry asked for, setpoints at 50 Hz, the climb to 1.5 m, landed disarmed, the hover thrust learnt.
  const { report } = checkHoverFlight(r);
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
  const r = await fly("cut", new Px4StandIn(), ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 30}", "{type: land}"], async (s) => {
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
  const r = await fly("pilot", new Px4StandIn(), ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 30}", "{type: land}"], async (s) => {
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
