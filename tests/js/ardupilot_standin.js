// An ArduPilot Copter stand-in for the mavlink hardware plugin's tests: the
// shared multirotor and link (multirotor_standin.js) under ArduCopter's rules
// as its source and wiki describe them (GCS_Common.cpp, ArduCopter's
// GCS_Mavlink.cpp and mode_guided.cpp, AP_Arming):
//   - HEARTBEAT with MAV_AUTOPILOT_ARDUPILOTMEGA (3); custom_mode is the
//     Copter mode number (STABILIZE 0 at start, GUIDED 4, LAND 9,
//     GUIDED_NOGPS 20, ...);
//   - MAV_CMD_DO_SET_MODE (param1 MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, param2
//     the mode number) and the SET_MODE message: COMMAND_ACK ACCEPTED, or
//     FAILED for a mode it does not have (SET_MODE's ack names command 11);
//   - MAV_CMD_COMPONENT_ARM_DISARM: arming runs the pre-arm checks; one
//     failing is a "PreArm: ..." STATUSTEXT (MAV_SEVERITY_CRITICAL) and
//     MAV_RESULT_FAILED; a mode that cannot arm (LAND, RTL, AUTO) is refused.
//     A MAVLink disarm is refused until the land detector says landed (a
//     second on the ground at low thrust), unless forced (param2 21196);
//   - SET_ATTITUDE_TARGET only in GUIDED / GUIDED_NOGPS: the thrust field is
//     thrust with GUID_OPTIONS bit 3 (8), else a climb rate (0.5 none);
//     the body rates are taken all three or none: a mask ignoring some of
//     them, a unit-less quaternion or an ignored thrust is refused (the
//     setpoint is not taken). No setpoint for GUID_TIMEOUT: level, hold
//     the altitude;
//   - the GCS failsafe (FS_GCS_ENABLE 5: LAND after FS_GCS_TIMEOUT) counts
//     only heartbeats from SYSID_MYGCS (255), and only once one was seen;
//   - LAND: level, down at LAND_SPEED (0.5 m/s), disarmed once landed.
"use strict";
const { MultirotorStandIn, MAV_RESULT, G } = require("./multirotor_standin");

const MODE = { STABILIZE: 0, ALT_HOLD: 2, AUTO: 3, GUIDED: 4, LOITER: 5, RTL: 6, LAND: 9, POSHOLD: 16, BRAKE: 17, GUIDED_NOGPS: 20 };
const NAME = Object.fromEntries(Object.entries(MODE).map(([k, v]) => [v, k]));
const ARMABLE = new Set([MODE.STABILIZE, MODE.ALT_HOLD, MODE.GUIDED, MODE.LOITER, MODE.POSHOLD, MODE.GUIDED_NOGPS]);
const FORCE_DISARM = 21196; // ArduPilot's magic param2 that skips the disarm checks
// ATTITUDE_TARGET_TYPEMASK bits.
const ROLL_RATE_IGNORE = 1, PITCH_RATE_IGNORE = 2, YAW_RATE_IGNORE = 4, THROTTLE_IGNORE = 64, ATTITUDE_IGNORE = 128;
const WPNAV_SPEED_UP = 2.5, WPNAV_SPEED_DN = 1.5, LAND_SPEED = 0.5; // m/s, ArduCopter's defaults

class ArduPilotStandIn extends MultirotorStandIn {
  /**
   * preArm: a failing pre-arm check's text ("PreArm: ..."), null when all pass;
   * guidOptions: GUID_OPTIONS (8: thrust is thrust); guidTimeout: GUID_TIMEOUT (s);
   * fsGcsTimeout: FS_GCS_TIMEOUT (s); mygcs: SYSID_MYGCS;
   * landDetect: s on the ground at low thrust before it says landed (LAND_DETECTOR_TRIGGER_SEC, 1).
   */
  constructor({ preArm = null, guidOptions = 8, guidTimeout = 0.5, fsGcsTimeout = 5, mygcs = 255, landDetect = 1.0, ...vehicle } = {}) {
    super(vehicle);
    Object.assign(this, { preArm, guidOptions, guidTimeout, fsGcsTimeout, mygcs, landDetect });
    this.mode = MODE.STABILIZE;
    this.landComplete = true;
    this.rejected = []; // setpoints it did not take: {t, why}
    this.taken = 0;
    this.lastGcs = null; // its GCS's last heartbeat (s)
  }

  heartbeat(hb) {
    hb.autopilot = 3; // MAV_AUTOPILOT_ARDUPILOTMEGA
    // CUSTOM_MODE_ENABLED | STABILIZE_ENABLED | MANUAL_INPUT_ENABLED (| GUIDED_ENABLED) (| SAFETY_ARMED)
    hb.baseMode = 1 | 16 | 64 | (this.mode === MODE.GUIDED ? 8 : 0) | (this.armed ? 128 : 0);
    hb.customMode = this.mode;
    hb.systemStatus = this.armed ? 4 : 3; // ACTIVE, STANDBY
  }

  inGuided() {
    return this.mode === MODE.GUIDED || this.mode === MODE.GUIDED_NOGPS;
  }

  setMode(base, custom) {
    if (!(base & 1)) return MAV_RESULT.UNSUPPORTED; // only custom modes: no mapping from MAV_MODE
    if (!(custom in NAME)) return MAV_RESULT.FAILED;
    this.mode = custom;
    return MAV_RESULT.ACCEPTED;
  }

  onMessage(header, m, t) {
    if (header.msgid === 0 && header.sysid === this.mygcs) this.lastGcs = t; // its GCS's heartbeat
    if (header.msgid === 11) { // SET_MODE: acked as if it were command 11
      this.log("set_mode_message", { custom: m.customMode });
      this.ack(11, this.setMode(m.baseMode, m.customMode));
    }
  }

  onCommand(m, t) {
    if (m.command === 176) {
      const custom = Math.round(m._param2);
      this.log("set_mode", { main: custom, name: NAME[custom] });
      return this.ack(176, this.setMode(Math.round(m._param1), custom));
    }
    if (m.command === 400) {
      if (Math.abs(m._param1 - 1) < 1e-6) {
        this.log("arm", { mode: this.mode });
        if (this.armed) return this.ack(400, MAV_RESULT.ACCEPTED);
        if (this.preArm) {
          this.say(this.preArm, 2);
          return this.ack(400, MAV_RESULT.FAILED);
        }
        if (!ARMABLE.has(this.mode)) {
          this.say("Arm: Mode not armable", 2);
          return this.ack(400, MAV_RESULT.FAILED);
        }
        this.armed = true;
        this.landComplete = true;
        return this.ack(400, MAV_RESULT.ACCEPTED);
      }
      if (Math.abs(m._param1) < 1e-6) {
        this.log("disarm", { mode: this.mode, landComplete: this.landComplete });
        if (this.armed && !this.landComplete && Math.round(m._param2) !== FORCE_DISARM) {
          this.log("disarm_refused");
          return this.ack(400, MAV_RESULT.FAILED);
        }
        this.armed = false;
        return this.ack(400, MAV_RESULT.ACCEPTED);
      }
    }
    this.ack(m.command, MAV_RESULT.UNSUPPORTED);
  }

  onSetpoint(m, t) {
    if (!this.inGuided()) return; // ignored outside the guided modes
    const mask = m.typeMask;
    const refuse = (why) => {
      if (!this.rejected.length) this.log("setpoint_rejected", { why, mask });
      this.rejected.push({ t, why });
    };
    if (mask & THROTTLE_IGNORE) return refuse("thrust ignored");
    if (mask & ATTITUDE_IGNORE) return refuse("rates only (not modelled)");
    const n2 = m.q.reduce((s, c) => s + c * c, 0);
    if (Math.abs(n2 - 1) >= 1e-3) return refuse("quaternion not of unit length");
    const rates = [ROLL_RATE_IGNORE, PITCH_RATE_IGNORE, YAW_RATE_IGNORE].filter((b) => !(mask & b)).length;
    if (rates !== 0 && rates !== 3) return refuse("body rates neither all given nor all ignored");
    ++this.taken;
    this.keepSetpoint(m, t);
    this.sp.useThrust = (this.guidOptions & 8) !== 0;
  }

  /** Thrust that climbs at `climb` m/s by ArduPilot's own vertical loop, at attitude q. */
  climbAt(q, climb) {
    return { q, thrust: this.hoverThrust * (1 + (2 * (this.v[2] + climb)) / G) };
  }

  control(t) {
    // The GCS failsafe: its GCS seen, then silent for FS_GCS_TIMEOUT: LAND.
    if (this.lastGcs !== null && t - this.lastGcs > this.fsGcsTimeout && this.mode !== MODE.LAND) {
      this.mode = MODE.LAND;
      this.log("gcs_failsafe");
      this.say("GCS Failsafe", 2);
    }
    if (this.inGuided()) {
      if (!this.sp || t - this.sp.t > this.guidTimeout) {
        if (!this.timedOut) this.log("guided_timeout");
        this.timedOut = true;
        return this.holdClimb(0); // level at its heading, holding the altitude
      }
      this.timedOut = false;
      if (this.sp.useThrust) return { q: this.sp.q, thrust: this.sp.thrust };
      const thr = Math.max(0, Math.min(1, this.sp.thrust));
      const climb = thr >= 0.5 ? (thr - 0.5) * 2 * WPNAV_SPEED_UP : (thr - 0.5) * 2 * WPNAV_SPEED_DN;
      return this.climbAt(this.sp.q, climb);
    }
    if (this.mode === MODE.LAND) return this.holdClimb(-LAND_SPEED);
    return { q: this.q, thrust: 0 }; // a pilot's mode with the sticks down: idle
  }

  onGround(t) {
    // The land detector: landDetect s on the ground with the thrust below the hover's.
    if (!this.armed) return;
    if (!this.landComplete && this.groundSince === undefined && !this.touchedDown) {
      this.touchedDown = true;
      this.log("touchdown");
    }
    if (this.lastThrust >= this.hoverThrust * 0.9) {
      this.groundSince = undefined; // the motors are not at their lower limit
      return;
    }
    if (this.onGroundFor(t) > this.landDetect) {
      if (!this.landComplete) this.log("land_complete");
      this.landComplete = true;
    }
    if (this.mode === MODE.LAND && this.landComplete) {
      this.armed = false;
      this.log("auto_disarm");
    }
  }

  step(dt, t) {
    if (this.p[2] < -0.05) this.landComplete = this.touchedDown = false; // off the ground
    super.step(dt, t);
  }
}

module.exports = { ArduPilotStandIn, MODE };
