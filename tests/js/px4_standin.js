// A PX4 stand-in for the mavlink hardware plugin's tests, written with
// node-mavlink (an implementation independent of Kestrel's codec). It is an
// autopilot on a UDP port with a simple multirotor under it:
//   - the vehicle: attitude following the setpoint with a first-order lag,
//     collective thrust scaled by a hover thrust Kestrel does not know, drag,
//     the ground at z = 0 (NED, down positive);
//   - PX4's rules: OFFBOARD is refused until setpoints have streamed (10 in
//     the last second); without setpoints for COM_OF_LOSS_T (0.5 s) in
//     OFFBOARD it lands by itself (AUTO.LAND) and disarms on the ground;
//   - its telemetry: HEARTBEAT 1 Hz, HIGHRES_IMU and ATTITUDE_QUATERNION
//     100 Hz, LOCAL_POSITION_NED 30 Hz, SYS_STATUS 2 Hz, RC_CHANNELS 10 Hz,
//     and TIMESYNC answers on its own boot clock.
// It records what Kestrel sent, in order, for the tests to check.
"use strict";
const dgram = require("node:dgram");
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } = require("node-mavlink");

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const G = 9.80665;
const OFFBOARD = 6 << 16;
const POSCTL = 3 << 16;
const AUTO_LAND = (4 << 16) | (6 << 24);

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
/** Moves q toward target by the fraction k (normalised lerp on the short way). */
function qtoward(q, target, k) {
  const dot = q.reduce((s, c, i) => s + c * target[i], 0);
  const t = dot < 0 ? target.map((c) => -c) : target;
  return qnorm(q.map((c, i) => c + k * (t[i] - c)));
}

class Px4StandIn {
  constructor({ hoverThrust = 0.42, yaw0 = 0.5, attitudeTau = 0.08 } = {}) {
    this.hoverThrust = hoverThrust;
    this.attitudeTau = attitudeTau;
    this.p = [0, 0, 0];
    this.v = [0, 0, 0];
    this.q = qyaw(yaw0);
    this.omega = [0, 0, 0];
    this.armed = false;
    this.mode = POSCTL;
    this.sp = null; // the last setpoint: {q, thrust, yawRate}
    this.rc7 = 1000; // the safety pilot's switch, off
    this.cut = false;
    this.events = []; // what Kestrel did, in order: {t, what, ...}
    this.setpointTimes = [];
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

  onPacket(packet) {
    ++this.frames;
    const cls = REGISTRY[packet.header.msgid];
    if (!cls) return;
    const m = packet.protocol.data(packet.payload, cls);
    const t = this.now();
    switch (packet.header.msgid) {
      case common.SetAttitudeTarget.MSG_ID: {
        this.setpointTimes.push(t);
        if (this.setpointTimes.length === 1) this.log("first_setpoint");
        this.sp = { q: [m.q[0], m.q[1], m.q[2], m.q[3]], thrust: m.thrust, yawRate: m.bodyYawRate, t };
        break;
      }
      case common.CommandLong.MSG_ID:
        this.onCommand(m, t);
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
        break;
    }
  }

  ack(command, result) {
    const a = new common.CommandAck();
    a.command = command;
    a.result = result;
    this.send(a);
  }
  say(text) {
    const s = new common.StatusText();
    s.severity = 4;
    s.text = text;
    this.send(s);
  }

  onCommand(m, t) {
    const ACCEPTED = 0, DENIED = 2;
    if (m.command === 511) {
      this.log("set_message_interval", { id: m._param1, us: m._param2 });
      this.ack(511, ACCEPTED);
    } else if (m.command === 176) {
      const main = Math.round(m._param2), sub = Math.round(m._param3);
      this.log("set_mode", { main, sub });
      if (main === 6) {
        const recent = this.setpointTimes.filter((s) => s > t - 1.0).length;
        if (recent < 10) {
          this.say("Offboard: no setpoint stream");
          return this.ack(176, DENIED);
        }
        this.mode = OFFBOARD;
      } else if (main === 4 && sub === 6) {
        this.mode = AUTO_LAND;
      } else {
        this.mode = (main << 16) | (sub << 24);
      }
      this.ack(176, ACCEPTED);
    } else if (m.command === 400) {
      const arm = m._param1 > 0.5;
      this.log(arm ? "arm" : "disarm", { mode: this.mode });
      if (arm && this.p[2] < -0.1) return this.ack(400, DENIED); // not in the air
      this.armed = arm;
      this.ack(400, ACCEPTED);
    } else {
      this.ack(m.command, 3); // unsupported
    }
  }

  step(dt, t) {
    if (dt <= 0) return;
    // PX4's offboard loss: no setpoint for COM_OF_LOSS_T in OFFBOARD: its own landing.
    if (this.mode === OFFBOARD && (!this.sp || t - this.sp.t > 0.5)) {
      this.mode = AUTO_LAND;
      this.log("offboard_lost");
    }
    let qTarget = this.q, thrust = 0;
    if (this.armed && this.mode === OFFBOARD && this.sp) {
      qTarget = qnorm(this.sp.q);
      thrust = this.sp.thrust;
    } else if (this.armed && this.mode === AUTO_LAND) {
      // Level, descending at 0.7 m/s by its own vertical loop.
      const yaw = Math.atan2(2 * (this.q[0] * this.q[3] + this.q[1] * this.q[2]), 1 - 2 * (this.q[2] ** 2 + this.q[3] ** 2));
      qTarget = qyaw(yaw);
      thrust = this.hoverThrust * (1 + (2 * (this.v[2] - 0.7)) / G);
    } else if (this.armed && this.sp) {
      thrust = 0; // armed in a pilot's mode with the sticks down: idle
    }
    const qPrev = this.q;
    this.q = qtoward(this.q, qTarget, Math.min(1, dt / this.attitudeTau));
    const dq = qmul(qconj(qPrev), this.q); // body frame rotation over dt
    this.omega = [1, 2, 3].map((i) => (2 * dq[i] * Math.sign(dq[0] || 1)) / dt);
    const f = this.armed ? (Math.max(0, Math.min(1, thrust)) / this.hoverThrust) * G : 0;
    const thrustNed = qrot(this.q, [0, 0, -f]);
    const a = [0, 1, 2].map((i) => thrustNed[i] + (i === 2 ? G : 0) - 0.3 * this.v[i]);
    for (let i = 0; i < 3; ++i) {
      this.v[i] += a[i] * dt;
      this.p[i] += this.v[i] * dt;
    }
    const onGround = this.p[2] >= 0;
    if (onGround) {
      this.p[2] = 0;
      this.v = [0, 0, Math.min(0, this.v[2])];
      a[0] = a[1] = 0;
      a[2] = Math.min(0, a[2]);
      if (this.mode === AUTO_LAND && this.armed && this.landedSince === undefined) this.landedSince = t;
      if (this.mode === AUTO_LAND && this.armed && t - this.landedSince > 1.0) {
        this.armed = false;
        this.log("auto_disarm");
      }
    } else {
      this.landedSince = undefined;
    }
    this.maxAltitude = Math.max(this.maxAltitude, -this.p[2]);
    this.accelBody = qrot(qconj(this.q), [a[0], a[1], a[2] - G]); // specific force, FRD
  }

  sendTelemetry(tick, t) {
    const bootMs = Math.round(t * 1000);
    if (tick % 100 === 1) {
      const hb = new minimal.Heartbeat();
      hb.type = 2;
      hb.autopilot = 12;
      hb.baseMode = 1 | (this.armed ? 128 : 0);
      hb.customMode = this.mode;
      hb.systemStatus = this.armed ? 4 : 3;
      hb.mavlinkVersion = 3;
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

module.exports = { Px4StandIn, OFFBOARD, POSCTL, AUTO_LAND };
