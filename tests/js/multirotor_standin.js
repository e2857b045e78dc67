// What the autopilot stand-ins for the mavlink plugin's tests share, written
// with node-mavlink (an implementation independent of Kestrel's codec): an
// autopilot on a UDP port with a simple multirotor under it.
//   - the vehicle: attitude following the setpoint with a first-order lag,
//     collective thrust scaled by a hover thrust Kestrel does not know, drag,
//     the ground at z = 0 (NED, down positive);
//   - its telemetry: HEARTBEAT 1 Hz, HIGHRES_IMU and ATTITUDE_QUATERNION
//     100 Hz, LOCAL_POSITION_NED 30 Hz, SYS_STATUS 2 Hz, RC_CHANNELS 10 Hz,
//     TIMESYNC answers on its own boot clock, SET_MESSAGE_INTERVAL accepted.
// The autopilot's own rules (its modes, what it accepts, how it lands) are a
// subclass's: px4_standin.js, ardupilot_standin.js. It records what Kestrel
// sent, in order, for the tests to check.
"use strict";
const dgram = require("node:dgram");
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } = require("node-mavlink");

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const G = 9.80665;
const MAV_RESULT = { ACCEPTED: 0, TEMPORARILY_REJECTED: 1, DENIED: 2, UNSUPPORTED: 3, FAILED: 4 };

// Quaternions [w, x, y, z].
const qmul = (a, b) => [
  a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
  a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
  a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
  a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
];
const qconj = (q) => [q[0], -q[1], -q[2], -q[3]];
const qnorm = (q) => {
  const n = Math.hypot(...q);
  return q.map((c) => c / n);
};
const qrot = (q, v) => qmul(qmul(q, [0, ...v]), qconj(q)).slice(1);
const qyaw = (yaw) => [Math.cos(yaw / 2), 0, 0, Math.sin(yaw / 2)];
const yawOf = (q) => Math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2));
/** Moves q toward target by the fraction k (normalised lerp on the short way). */
function qtoward(q, target, k) {
  const dot = q.reduce((s, c, i) => s + c * target[i], 0);
  const t = dot < 0 ? target.map((c) => -c) : target;
  return qnorm(q.map((c, i) => c + k * (t[i] - c)));
}

/**
 * The vehicle and the link. A subclass supplies the autopilot:
 *   heartbeat(hb)        fills HEARTBEAT's autopilot, base_mode, custom_mode, system_status
 *   onCommand(m, t)      a COMMAND_LONG other than SET_MESSAGE_INTERVAL
 *   onSetpoint(m, t)     a SET_ATTITUDE_TARGET (after it is recorded)
 *   onMessage(id, m, t)  any other message (optional)
 *   control(t)           {q, thrust} the motors fly now (before the physics step)
 *   onGround(t, dt)      each step the vehicle sits on the ground (optional)
 */
class MultirotorStandIn {
  constructor({ hoverThrust = 0.42, yaw0 = 0.5, attitudeTau = 0.08 } = {}) {
    this.hoverThrust = hoverThrust;
    this.attitudeTau = attitudeTau;
    this.p = [0, 0, 0];
    this.v = [0, 0, 0];
    this.q = qyaw(yaw0);
    this.omega = [0, 0, 0];
    this.armed = false;
    this.sp = null; // the last setpoint: {q, thrust, yawRate, typeMask, t}
    this.rc7 = 1000; // the safety pilot's switch, off
    this.cut = false;
    this.events = []; // what Kestrel did, in order: {t, what, ...}
    this.setpointTimes = [];
    this.said = []; // the STATUSTEXTs it sent
    this.frames = 0;
    this.maxAltitude = 0;
    this.t0 = process.hrtime.bigint();
    this.seq = 0;
    this.proto = new MavLinkProtocolV2(1, 1);
    this.socket = dgram.createSocket("udp4");
    this.splitter = new MavLinkPacketSplitter();
    this.splitter.pipe(new MavLinkPacketParser()).on("data", (p) => this.onPacket(p));
    this.socket.on("message", (buf, rinfo) => {
      if (this.cut) return;
      this.peer = rinfo;
      this.splitter.write(buf);
    });
  }

  /** Seconds since the stand-in booted: its clock, not Kestrel's. */
  now() {
    return Number(process.hrtime.bigint() - this.t0) / 1e9;
  }
  log(what, extra = {}) {
    this.events.push({ t: this.now(), what, ...extra });
  }
  yaw() {
    return yawOf(this.q);
  }

  async listen() {
    await new Promise((resolve) => this.socket.bind(0, "127.0.0.1", resolve));
    this.port = this.socket.address().port;
    let last = this.now();
    let tick = 0;
    this.timer = setInterval(() => {
      const t = this.now();
      this.step(Math.min(0.05, t - last), t);
      last = t;
      ++tick;
      this.sendTelemetry(tick, t);
    }, 10);
    return this.port;
  }
  close() {
    clearInterval(this.timer);
    this.socket.close();
  }
  /** Invalid frames node-mavlink's splitter saw in what Kestrel sent. */
  invalid() {
    return this.splitter.invalidPackages;
  }

  send(msg) {
    if (this.cut || !this.peer) return;
    this.socket.send(this.proto.serialize(msg, this.seq++ & 0xff), this.peer.port, this.peer.address);
  }
  ack(command, result) {
    const a = new common.CommandAck();
    a.command = command;
    a.result = result;
    this.send(a);
  }
  /** A STATUSTEXT; severity 2 is MAV_SEVERITY_CRITICAL, 4 WARNING. */
  say(text, severity = 4) {
    const s = new common.StatusText();
    s.severity = severity;
    s.text = text;
    this.said.push(text);
    this.send(s);
  }

  onPacket(packet) {
    ++this.frames;
    const cls = REGISTRY[packet.header.msgid];
    if (!cls) return;
    const m = packet.protocol.data(packet.payload, cls);
    const t = this.now();
    switch (packet.header.msgid) {
      case common.SetAttitudeTarget.MSG_ID: {
        this.setpointTimes.push(t);
        if (this.setpointTimes.length === 1) this.log("first_setpoint", { typeMask: m.typeMask });
        this.onSetpoint(m, t);
        break;
      }
      case common.CommandLong.MSG_ID:
        if (m.command === 511) {
          this.log("set_message_interval", { id: m._param1, us: m._param2 });
          this.ack(511, MAV_RESULT.ACCEPTED);
        } else {
          this.onCommand(m, t);
        }
        break;
      case common.TimeSync.MSG_ID:
        if (BigInt(m.tc1) === 0n) {
          const r = new common.TimeSync();
          r.tc1 = BigInt(Math.round(t * 1e9));
          r.ts1 = m.ts1;
          this.send(r);
        }
        break;
      default:
        if (this.onMessage) this.onMessage(packet.header, m, t);
        break;
    }
  }

  /** The setpoint as it comes: the quaternion, thrust, yaw rate and mask. */
  keepSetpoint(m, t) {
    this.sp = { q: [m.q[0], m.q[1], m.q[2], m.q[3]], thrust: m.thrust, yawRate: m.bodyYawRate, typeMask: m.typeMask, t };
  }

  /** The autopilot's own vertical loop: level at its heading, climbing at `climb` m/s (up positive). */
  holdClimb(climb) {
    return { q: qyaw(this.yaw()), thrust: this.hoverThrust * (1 + (2 * (this.v[2] + climb)) / G) };
  }

  step(dt, t) {
    if (dt <= 0) return;
    const { q: qTarget, thrust } = this.armed ? this.control(t) : { q: this.q, thrust: 0 };
    this.lastThrust = thrust;
    const qPrev = this.q;
    this.q = qtoward(this.q, qnorm(qTarget), Math.min(1, dt / this.attitudeTau));
    const dq = qmul(qconj(qPrev), this.q); // body frame rotation over dt
    this.omega = [1, 2, 3].map((i) => (2 * dq[i] * Math.sign(dq[0] || 1)) / dt);
    const f = this.armed ? (Math.max(0, Math.min(1, thrust)) / this.hoverThrust) * G : 0;
    const thrustNed = qrot(this.q, [0, 0, -f]);
    const a = [0, 1, 2].map((i) => thrustNed[i] + (i === 2 ? G : 0) - 0.3 * this.v[i]);
    for (let i = 0; i < 3; ++i) {
      this.v[i] += a[i] * dt;
      this.p[i] += this.v[i] * dt;
    }
    if (this.p[2] >= 0) {
      this.p[2] = 0;
      this.v = [0, 0, Math.min(0, this.v[2])];
      a[0] = a[1] = 0;
      a[2] = Math.min(0, a[2]);
      if (this.onGround) this.onGround(t, dt);
    } else {
      this.groundSince = undefined;
    }
    this.maxAltitude = Math.max(this.maxAltitude, -this.p[2]);
    this.accelBody = qrot(qconj(this.q), [a[0], a[1], a[2] - G]); // specific force, FRD
  }
  /** s the vehicle has sat on the ground, from the first step it did. */
  onGroundFor(t) {
    if (this.groundSince === undefined) this.groundSince = t;
    return t - this.groundSince;
  }

  sendTelemetry(tick, t) {
    const bootMs = Math.round(t * 1000);
    if (tick % 100 === 1) {
      const hb = new minimal.Heartbeat();
      hb.type = 2; // MAV_TYPE_QUADROTOR
      hb.mavlinkVersion = 3;
      this.heartbeat(hb);
      this.send(hb);
    }
    const imu = new common.HighresImu();
    imu.timeUsec = BigInt(Math.round(t * 1e6));
    const f = this.accelBody || [0, 0, -G];
    [imu.xacc, imu.yacc, imu.zacc] = f;
    [imu.xgyro, imu.ygyro, imu.zgyro] = this.omega;
    imu.fieldsUpdated = 0x3f;
    this.send(imu);
    const att = new common.AttitudeQuaternion();
    att.timeBootMs = bootMs;
    [att.q1, att.q2, att.q3, att.q4] = this.q;
    [att.rollspeed, att.pitchspeed, att.yawspeed] = this.omega;
    att.reprOffsetQ = [0, 0, 0, 0];
    this.send(att);
    if (tick % 3 === 0) {
      const lp = new common.LocalPositionNed();
      lp.timeBootMs = bootMs;
      [lp.x, lp.y, lp.z] = this.p;
      [lp.vx, lp.vy, lp.vz] = this.v;
      this.send(lp);
    }
    if (tick % 10 === 0) {
      const rc = new common.RcChannels();
      rc.timeBootMs = bootMs;
      rc.chancount = 8;
      for (let i = 1; i <= 18; ++i) rc[`chan${i}Raw`] = i <= 8 ? 1500 : 65535;
      rc.chan7Raw = this.rc7;
      rc.rssi = 255;
      this.send(rc);
    }
    if (tick % 50 === 0) {
      const ss = new common.SysStatus();
      ss.voltageBattery = 16200;
      ss.currentBattery = -1;
      ss.batteryRemaining = 80;
      this.send(ss);
    }
  }
}

module.exports = { MultirotorStandIn, MAV_RESULT, G, qyaw, qnorm };
