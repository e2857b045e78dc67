// The mavlink hardware plugin with `autopilot: ardupilot` against an
// ArduPilot Copter stand-in written with node-mavlink (ardupilot_standin.js):
// `kestrel run --realtime` flies its vehicle over loopback UDP
// (standin_flight.js).
//   1. take-off, hover, land: every frame decodes, the handshake runs in
//      ArduPilot's order (GUIDED_NOGPS asked for by DO_SET_MODE, then the
//      arming), every setpoint is one ArduPilot takes (its type_mask, a unit
//      quaternion), at the control rate; the climb reaches the take-off
//      altitude and the vehicle lands and is disarmed once ArduPilot's land
//      detector lets it be (disarms before it refused, and repeated);
//   2. a failing pre-arm check: ArduPilot's "PreArm: ..." STATUSTEXT and
//      MAV_RESULT_FAILED; the flight ends on the ground with an error that
//      quotes the autopilot;
//   3. the link cut both ways in the air: ArduPilot's GUID_TIMEOUT levels
//      and holds the altitude (it stays in GUIDED_NOGPS), Kestrel's
//      autopilot_link failsafe lands it once the link is back.
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const { ArduPilotStandIn, MODE } = require("./ardupilot_standin");
const { fly, waitUntil, checkHoverFlight } = require("./standin_flight");

const ARDUPILOT = { hardware: "    autopilot: ardupilot" };
const MISSION = ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 3}", "{type: land}"];

test("take-off, hover and land on the ArduPilot stand-in: GUIDED_NOGPS then arming, setpoints it takes", async () => {
  // A slow land detector (4 s; ArduPilot's is 1 s at its quickest): Kestrel's
  // first disarm, about 2 s after the touchdown here, is refused and must be asked again.
  const r = await fly("ardupilot", new ArduPilotStandIn({ landDetect: 4.0 }), MISSION,
    async (s) => waitUntil(() => s.armed && -s.p[2] > 1.0, "the take-off"), ARDUPILOT);
  const { standin } = r;
  assert.equal(standin.invalid(), 0, "frames node-mavlink could not split or checksum");
  const order = standin.events.map((e) => e.what).filter((w) => ["set_mode", "arm", "disarm"].includes(w));
  // The mode first, by its Copter number, then the arming; a disarm at the end.
  const first = (w) => order.indexOf(w);
  assert.ok(first("set_mode") >= 0 && first("set_mode") < first("arm"), order.join(","));
  const modeReq = standin.events.find((e) => e.what === "set_mode");
  assert.equal(modeReq.main, MODE.GUIDED_NOGPS, "GUIDED_NOGPS (20) asked for");
  const armReq = standin.events.find((e) => e.what === "arm");
  assert.equal(armReq.mode, MODE.GUIDED_NOGPS, "armed in GUIDED_NOGPS");
  assert.equal(order[order.length - 1], "disarm", order.join(","));
  // Every setpoint in GUIDED_NOGPS taken: none refused for its mask or quaternion.
  assert.deepEqual(standin.rejected.slice(0, 3), [], "setpoints ArduPilot would refuse");
  assert.ok(standin.taken > 200, `setpoints taken: ${standin.taken}`);
  assert.ok(!standin.events.some((e) => e.what === "guided_timeout"), "GUID_TIMEOUT struck in the flight");
  // The telemetry asked for, setpoints at 50 Hz, the climb to 1.5 m, landed disarmed, the hover thrust learnt.
  const { median, p99, report } = checkHoverFlight(r);
  assert.equal(report.autopilot, "ArduPilot");
  const refusedDisarms = standin.events.filter((e) => e.what === "disarm_refused").length;
  assert.ok(refusedDisarms >= 1, "no disarm came before the land detector's verdict: the repeat untested");
  const touchdown = standin.events.find((e) => e.what === "touchdown");
  const disarmed = standin.events.filter((e) => e.what === "disarm").pop();
  // The figures, for the log (docs/mavlink.md quotes them).
  console.log(`ardupilot: setpoint median ${(median * 1e3).toFixed(1)} ms p99 ${(p99 * 1e3).toFixed(1)} ms, ` +
    `peak ${standin.maxAltitude.toFixed(2)} m, landed at ${(-standin.p[2]).toFixed(3)} m, ` +
    `disarms refused before the land detector ${refusedDisarms}, disarmed ${(disarmed.t - touchdown.t).toFixed(2)} s ` +
    `after the touchdown, hover thrust ${report.hover_thrust_estimate.toFixed(3)}`);
});

test("ArduPilot refuses the arming (a PreArm check): Kestrel ends on the ground, quoting it", async () => {
  const preArm = "PreArm: RC not calibrated";
  const r = await fly("ardupilot-prearm", new ArduPilotStandIn({ preArm }), MISSION, async () => {}, ARDUPILOT);
  const { standin, summary } = r;
  assert.ok(standin.events.some((e) => e.what === "arm"), "it asked to arm");
  assert.equal(standin.armed, false);
  assert.ok(standin.maxAltitude < 0.01, `it flew: ${standin.maxAltitude} m`);
  assert.equal(summary.success, false);
  assert.match(String(summary.failure), /ArduPilot refused arming: MAV_RESULT_FAILED/, JSON.stringify(summary.failure));
  assert.ok(String(summary.failure).includes(preArm), JSON.stringify(summary.failure));
});

test("the link cut in the air: ArduPilot's GUID_TIMEOUT holds, Kestrel's failsafe lands it once the link is back", async () => {
  let cutAt = 0;
  const r = await fly("ardupilot-cut", new ArduPilotStandIn(), ["{type: takeoff, altitude: 1.5}", "{type: hover, duration: 30}", "{type: land}"],
    async (s) => {
      await waitUntil(() => s.armed && -s.p[2] > 1.3, "the take-off");
      await new Promise((res) => setTimeout(res, 1000));
      s.cut = true; // both ways
      cutAt = -s.p[2];
      await new Promise((res) => setTimeout(res, 3000));
      s.heldAt = -s.p[2];
      s.cut = false;
    }, ARDUPILOT);
  const { standin, summary } = r;
  // Its setpoints gone for GUID_TIMEOUT: level, the altitude held (no GCS seen: no GCS failsafe).
  assert.ok(standin.events.some((e) => e.what === "guided_timeout"), "GUID_TIMEOUT never struck");
  assert.ok(!standin.events.some((e) => e.what === "gcs_failsafe"), "a GCS failsafe without a GCS");
  assert.ok(Math.abs(standin.heldAt - cutAt) < 0.5, `held at ${standin.heldAt} m, cut at ${cutAt} m`);
  // Kestrel's own failsafe lands; ArduPilot never left GUIDED_NOGPS, so Kestrel's setpoints fly it down.
  const causes = summary.failsafes.map((f) => f.cause).join(" | ");
  assert.ok(summary.failsafes.some((f) => f.to === "land"), `failsafes: ${causes}`);
  assert.equal(summary.success, false);
  assert.equal(standin.mode, MODE.GUIDED_NOGPS);
  assert.ok(-standin.p[2] < 0.05 && !standin.armed, `ended at ${-standin.p[2]} m, armed ${standin.armed}`);
  console.log(`ardupilot cut: cut at ${cutAt.toFixed(2)} m, held at ${standin.heldAt.toFixed(2)} m; failsafes ${causes}; ` +
    `flight mode ${summary.flight_mode}`);
});
