// A PX4 stand-in for the mavlink hardware plugin's tests: the shared
// multirotor and link (multirotor_standin.js) under PX4's rules:
//   - custom_mode = main << 16 | sub << 24 (POSCTL at start), MAV_AUTOPILOT_PX4;
//   - OFFBOARD is refused until setpoints have streamed (10 in the last
//     second); without setpoints for COM_OF_LOSS_T (0.5 s) in OFFBOARD it
//     lands by itself (AUTO.LAND) and disarms on the ground.
"use strict";
const { MultirotorStandIn, MAV_RESULT } = require("./multirotor_standin");

const OFFBOARD = 6 << 16;
const POSCTL = 3 << 16;
const AUTO_LAND = (4 << 16) | (6 << 24);

class Px4StandIn extends MultirotorStandIn {
  constructor(options = {}) {
    super(options);
    this.mode = POSCTL;
  }

  heartbeat(hb) {
    hb.autopilot = 12; // MAV_AUTOPILOT_PX4
    hb.baseMode = 1 | (this.armed ? 128 : 0);
    hb.customMode = this.mode;
    hb.systemStatus = this.armed ? 4 : 3;
  }

  onSetpoint(m, t) {
    this.keepSetpoint(m, t);
  }

  onCommand(m, t) {
    if (m.command === 176) {
      const main = Math.round(m._param2), sub = Math.round(m._param3);
      this.log("set_mode", { main, sub });
      if (main === 6) {
        const recent = this.setpointTimes.filter((s) => s > t - 1.0).length;
        if (recent < 10) {
          this.say("Offboard: no setpoint stream");
          return this.ack(176, MAV_RESULT.DENIED);
        }
        this.mode = OFFBOARD;
      } else if (main === 4 && sub === 6) {
        this.mode = AUTO_LAND;
      } else {
        this.mode = (main << 16) | (sub << 24);
      }
      this.ack(176, MAV_RESULT.ACCEPTED);
    } else if (m.command === 400) {
      const arm = m._param1 > 0.5;
      this.log(arm ? "arm" : "disarm", { mode: this.mode });
      if (arm && this.p[2] < -0.1) return this.ack(400, MAV_RESULT.DENIED); // not in the air
      this.armed = arm;
      this.ack(400, MAV_RESULT.ACCEPTED);
    } else {
      this.ack(m.command, MAV_RESULT.UNSUPPORTED);
    }
  }

  control(t) {
    // PX4's offboard loss: no setpoint for COM_OF_LOSS_T in OFFBOARD: its own landing.
    if (this.mode === OFFBOARD && (!this.sp || t - this.sp.t > 0.5)) {
      this.mode = AUTO_LAND;
      this.log("offboard_lost");
    }
    if (this.mode === OFFBOARD) return { q: this.sp.q, thrust: this.sp.thrust };
    if (this.mode === AUTO_LAND) return this.holdClimb(-0.7); // level, down at 0.7 m/s
    return { q: this.q, thrust: 0 }; // armed in a pilot's mode with the sticks down: idle
  }

  onGround(t) {
    // AUTO.LAND's land detector: a second on the ground, then disarmed.
    if (this.mode === AUTO_LAND && this.armed && this.onGroundFor(t) > 1.0) {
      this.armed = false;
      this.log("auto_disarm");
    }
  }
}

module.exports = { Px4StandIn, OFFBOARD, POSCTL, AUTO_LAND };
