// Kestrel's MAVLink codec (plugins/hardware/mavlink/codec) against an
// independent implementation, node-mavlink: every frame Kestrel writes is
// split, checksummed and decoded by node-mavlink to the values written, and
// every frame node-mavlink writes (MAVLink 2 and 1) is decoded by Kestrel's
// parser to the values node-mavlink was given. The codec's side is
// mavlink_probe (MAVLINK_PROBE, set by CTest).
"use strict";
const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { execFileSync } = require("node:child_process");
const { Readable } = require("node:stream");
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2, minimal, common } =
  require("node-mavlink");

const PROBE = process.env.MAVLINK_PROBE;
if (!PROBE || !fs.existsSync(PROBE)) throw new Error("set MAVLINK_PROBE to the mavlink_probe binary (CTest does)");
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), `kestrel-mavlink-${process.pid}-`));
process.on("exit", () => fs.rmSync(tmp, { recursive: true, force: true }));

/** node-mavlink's packets of a byte buffer, with its splitter's counts. */
async function split(buf) {
  const splitter = new MavLinkPacketSplitter();
  const packets = [];
  const reader = Readable.from([buf]).pipe(splitter).pipe(new MavLinkPacketParser());
  for await (const p of reader) packets.push(p);
  return { packets, invalid: splitter.invalidPackages, unknown: splitter.unknownPackagesCount ?? 0 };
}
const near = (a, b, tol = 1e-6) => assert.ok(Math.abs(a - b) <= tol, `${a} != ${b}`);

test("node-mavlink decodes every frame Kestrel writes", async () => {
  const file = path.join(tmp, "kestrel.bin");
  execFileSync(PROBE, ["write", file]);
  const { packets, invalid } = await split(fs.readFileSync(file));
  assert.equal(invalid, 0, "checksum or framing errors");
  assert.deepEqual(packets.map((p) => p.header.msgid), [0, 82, 76, 111]);
  packets.forEach((p, i) => {
    assert.equal(p.header.magic, 0xfd);
    assert.equal(p.header.seq, i);
    assert.equal(p.header.sysid, 255);
    assert.equal(p.header.compid, 190);
  });
  const data = packets.map((p) => p.protocol.data(p.payload, REGISTRY[p.header.msgid]));
  assert.equal(data[0].type, 2);
  assert.equal(data[0].autopilot, 8);
  assert.equal(data[0].systemStatus, 4);
  const sat = data[1];
  assert.equal(sat.timeBootMs, 123456);
  assert.equal(sat.targetSystem, 1);
  assert.equal(sat.typeMask, 0x03);
  [0.9961947, 0, 0.0871557, 0].forEach((q, i) => near(sat.q[i], q));
  near(sat.bodyYawRate, 0.25);
  near(sat.thrust, 0.55);
  assert.equal(data[2].command, 400);
  near(data[2]._param1, 1);
  assert.equal(BigInt(data[3].ts1), 987654321012345n);
});

test("Kestrel decodes every frame node-mavlink writes, MAVLink 2 and 1", () => {
  const v2 = new MavLinkProtocolV2(1, 1);
  const frames = [];
  const hb = new minimal.Heartbeat();
  hb.type = 2; hb.autopilot = 12; hb.baseMode = 0x81; hb.customMode = 6 << 16; hb.systemStatus = 4; hb.mavlinkVersion = 3;
  frames.push(v2.serialize(hb, 0));
  const ss = new common.SysStatus();
  ss.voltageBattery = 24300; ss.currentBattery = 1234; ss.batteryRemaining = 57;
  frames.push(v2.serialize(ss, 1));
  const aq = new common.AttitudeQuaternion();
  aq.timeBootMs = 4242; aq.q1 = 0.9; aq.q2 = 0.1; aq.q3 = -0.2; aq.q4 = 0.3; aq.rollspeed = 0.01; aq.pitchspeed = -0.02; aq.yawspeed = 0.5;
  aq.reprOffsetQ = [0, 0, 0, 0];
  frames.push(v2.serialize(aq, 2));
  const hi = new common.HighresImu();
  hi.timeUsec = 1234567890123n; hi.xacc = 0.1; hi.yacc = -0.2; hi.zacc = -9.81; hi.xgyro = 0.001; hi.ygyro = 0.002; hi.zgyro = -0.003;
  hi.fieldsUpdated = 0x3f;
  frames.push(v2.serialize(hi, 3));
  const rc = new common.RcChannels();
  rc.chancount = 8;
  for (let i = 1; i <= 18; ++i) rc[`chan${i}Raw`] = 1000 + 50 * i;
  frames.push(v2.serialize(rc, 4));
  const ts = new common.TimeSync();
  ts.tc1 = 0n; ts.ts1 = -123456789012345n;
  frames.push(v2.serialize(ts, 5));
  const ack = new common.CommandAck();
  ack.command = 176; ack.result = 4;
  frames.push(v2.serialize(ack, 6));
  const hb1 = new minimal.Heartbeat();
  hb1.type = 2; hb1.autopilot = 3; hb1.customMode = 4; hb1.mavlinkVersion = 3;
  frames.push(new MavLinkProtocolV1(7, 1).serialize(hb1, 7));
  const file = path.join(tmp, "node.bin");
  fs.writeFileSync(file, Buffer.concat(frames));
  const lines = execFileSync(PROBE, ["read", file], { encoding: "utf8" }).trim().split("\n").map((l) => JSON.parse(l));
  const counts = lines.pop().counts;
  assert.deepEqual(counts, { frames: 8, bad_checksum: 0, unknown: 0 });
  assert.deepEqual(lines.map((l) => l.msgid), [0, 1, 31, 105, 65, 111, 77, 0]);
  assert.deepEqual(lines.map((l) => l.seq), [0, 1, 2, 3, 4, 5, 6, 7]);
  const [h, s, a, imu, r, t, c, h1] = lines;
  assert.equal(h.autopilot, 12);
  assert.equal(h.baseMode, 0x81);
  assert.equal(h.customMode, 6 << 16);
  assert.equal(s.voltageBattery, 24300);
  assert.equal(s.currentBattery, 1234);
  assert.equal(s.batteryRemaining, 57);
  [0.9, 0.1, -0.2, 0.3].forEach((q, i) => near(a.q[i], q));
  [0.01, -0.02, 0.5].forEach((w, i) => near(a.rates[i], w));
  assert.equal(imu.timeUsec, 1234567890123);
  [0.1, -0.2, -9.81].forEach((v, i) => near(imu.acc[i], v, 1e-5));
  [0.001, 0.002, -0.003].forEach((v, i) => near(imu.gyro[i], v));
  assert.equal(r.chancount, 8);
  assert.deepEqual(r.raw, Array.from({ length: 18 }, (_, i) => 1050 + 50 * i));
  assert.equal(t.ts1, -123456789012345);
  assert.equal(c.command, 176);
  assert.equal(c.result, 4);
  assert.equal(h1.v1, true);
  assert.equal(h1.sysid, 7);
  assert.equal(h1.customMode, 4);
});
