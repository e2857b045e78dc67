// Hardware `mavlink`: a PX4 (offboard) or ArduPilot (guided, no GNSS)
// autopilot over MAVLink 2, on UDP or a serial line (issue 25). The
// executive's attitude commands go out at the control rate as
// SET_ATTITUDE_TARGET; the autopilot's IMU and fused attitude come in as the
// slots' IMU; its heartbeat, battery and RC switches become the flight
// controller status the executive follows (slots/hardware.hpp). docs/vehicle.md.
//
// Threads: advance() and command() run on the loop's thread, failsafe() on
// the watchdog's; one mutex keeps them apart (no call blocks under it: the
// link never blocks).
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>
#include <thread>

#include "autopilot/climb_thrust.hpp"
#include "autopilot/dialect.hpp"
#include "autopilot/handshake.hpp"
#include "autopilot/telemetry.hpp"
#include "autopilot/time_sync.hpp"
#include "frame.hpp"
#include "kestrel/slots/hardware.hpp"
#include "link/link.hpp"

namespace kestrel::mavlink {
namespace {

int64_t host_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

constexpr uint8_t kMavTypeOnboardController = 18, kMavAutopilotInvalid = 8, kMavStateActive = 4;
constexpr uint8_t kMavTypeGcs = 6;

/// The autopilot's local position as ground truth, for SITL (sitl_truth).
class AutopilotTruth final : public GroundTruthSource {
 public:
  std::deque<TruthState> history;  ///< flight clock, oldest first
  TruthState truth() const override { return history.empty() ? TruthState() : history.back(); }
  TruthState truth_at(double t) const override {
    if (history.empty()) return TruthState();
    for (auto it = history.rbegin(); it != history.rend(); ++it)
      if (it->t <= t) return *it;
    return history.front();
  }
  double clearance() const override { return std::numeric_limits<double>::infinity(); }
  int collisions() const override { return 0; }
};

class MavlinkHardware final : public Hardware {
 public:
  ~MavlinkHardware() override = default;

  void configure(const Params& p, Context& ctx) override {
    ctx_ = &ctx;
    url_ = p.get_string("connection");
    link_ = open_link(url_);  // a bad URL or a port in use fails the configuration, naming the URL
    const std::string ap = p.get_string("autopilot");
    if (ap != "auto") dialect_ = Dialect::named(ap);
    sysid_ = static_cast<uint8_t>(p.get_int("system_id"));
    compid_ = static_cast<uint8_t>(p.get_int("component_id"));
    target_sys_ = static_cast<uint8_t>(p.get_int("target_system"));
    connect_timeout_ = p.get_double("connect_timeout");
    heartbeat_timeout_ = p.get_double("heartbeat_timeout");
    hs_config_.preroll = p.get_double("offboard_preroll");
    hs_config_.retry = p.get_double("command_retry");
    hs_config_.timeout = p.get_double("handshake_timeout");
    rates_ = {{HighresImu::kId, p.get_double("imu_rate")},
              {AttitudeQuaternion::kId, p.get_double("attitude_rate")},
              {LocalPositionNed::kId, p.get_double("position_rate")},
              {SysStatus::kId, 2.0},
              {RcChannels::kId, p.get_double("rc_rate")}};
    ClimbThrustParams ct;
    ct.hover_thrust = p.get_double("hover_thrust");
    ct.climb_gain = p.get_double("climb_gain");
    ct.climb_integral = p.get_double("climb_integral");
    ct.max_thrust = p.get_double("max_thrust");
    ct.adapt_time = p.get_double("hover_adapt_time");
    thrust_ = ClimbThrust(ct);
    override_channel_ = static_cast<int>(p.get_int("override_channel"));
    override_us_ = static_cast<uint16_t>(p.get_int("override_threshold"));
    battery_land_v_ = p.get_double("battery_land_voltage");
    battery_land_frac_ = p.get_double("battery_land_percent") / 100.0;
    sitl_truth_ = p.get_bool("sitl_truth");
    const auto& xyz = p.get_vector("lidar_mount_xyz");
    const auto& rpy = p.get_vector("lidar_mount_rpy");
    extrinsic_ = Iso3::Identity();
    extrinsic_.translation() = Vec3(xyz[0], xyz[1], xyz[2]);
    extrinsic_.linear() = (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
                           Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
                              .toRotationMatrix();
  }

  // Nothing to do: the link is open (configure) and the autopilot is looked
  // for from the first advance(). The executive waits in standby until the
  // hand-over, and ends the flight on the ground when no autopilot beats
  // within connect_timeout (flight_controller().error).
  void activate() override {}
  void deactivate() override {}

  void advance(double t_end, SensorSink& sink) override {
    std::lock_guard<std::mutex> l(m_);
    const int64_t now = host_ns();
    // The flight clock starts at the first step: flight t = host - epoch.
    // While it stands at 0 (the executive waiting for the autopilot) its zero is now.
    if (!epoch_ || t_end <= 0) epoch_ = now - static_cast<int64_t>(t_end * 1e9);
    drain(now);
    if (!hb_.seen) {
      send_heartbeat_every_second(now);  // udpout: an autopilot that waits to be spoken to
      if (now - *epoch_ > static_cast<int64_t>(connect_timeout_ * 1e9) && no_autopilot_.empty())
        no_autopilot_ = "no HEARTBEAT from an autopilot on " + url_ + " within " +
                        std::to_string(static_cast<int>(connect_timeout_)) +
                        " s (connection, autopilot running, its MAVLink port and baud rate?)";
      return;
    }
    if (!streams_asked_) {
      for (const auto& [id, hz] : rates_) request_interval(id, hz);
      streams_asked_ = true;
      ctx_->log(LogLevel::Info, std::string("mavlink: ") + dialect_->name() + " autopilot " +
                                    std::to_string(target_sys_) + " on " + url_ + " in " +
                                    dialect_->mode_name(hb_.custom_mode) + (hb_.armed ? ", armed" : ", disarmed"));
    }
    send_heartbeat_every_second(now);
    if (now - last_timesync_sent_ > 1'000'000'000) {
      Timesync ts;
      ts.ts1 = now;
      send(ts);
      last_timesync_sent_ = now;
    }
    link_ok_ = now - last_heartbeat_ < static_cast<int64_t>(heartbeat_timeout_ * 1e9);
    watch_rc(now);
    deliver_imu(t_end, now, sink);
    if (sitl_truth_) keep_truth(now);
  }

  void command(const AttitudeCommand& cmd) override {
    std::lock_guard<std::mutex> l(m_);
    if (failsafe_ || !hs_) return;  // the autopilot's failsafe has the vehicle
    const int64_t now = host_ns();
    if (auto c = hs_->step(now * 1e-9, cmd.armed, hb_)) {
      c->target_system = target_sys_;
      c->target_component = target_comp_;
      send(*c);
    }
    const Handshake::Phase ph = hs_->phase();
    if (ph == Handshake::Phase::Yielded || ph == Handshake::Phase::Failed || ph == Handshake::Phase::Done) return;
    const double heading = heading_of(telemetry_.attitude());
    const bool flying = hs_->in_control();
    const double dt = std::clamp(cmd.t - last_cmd_t_, 0.0, 0.1);
    last_cmd_t_ = cmd.t;
    if (!flying) yaw_sp_ = heading;
    else yaw_sp_ = heading + std::clamp(wrap(yaw_sp_ + cmd.yaw_rate * dt - heading), -kMaxYawLead, kMaxYawLead);
    // Before the autopilot is ours (and while it arms): level at idle, as PX4 wants the stream.
    const double roll = flying ? cmd.roll : 0.0, pitch = flying ? cmd.pitch : 0.0;
    const Eigen::Matrix3d r_map = attitude_of_command(yaw_sp_, roll, pitch);
    const double cos_tilt = std::cos(roll) * std::cos(pitch);
    double thrust = 0;
    const bool integrate = airborne_or_climbing(cmd);
    if (!integrate) thrust_.reset();
    if (flying && cmd.armed) thrust = thrust_.thrust(cmd.climb_rate, climb_rate(now), cos_tilt, integrate ? dt : 0.0);
    SetAttitudeTarget sp;
    sp.time_boot_ms = static_cast<uint32_t>((now / 1'000'000) & 0xFFFFFFFF);
    sp.target_system = target_sys_;
    sp.target_component = target_comp_;
    // The attitude carries roll and pitch; the yaw rate goes too where the autopilot takes it
    // (PX4), else the quaternion's yaw, integrated from it, is the turn (ArduPilot).
    sp.type_mask = dialect_->attitude_type_mask();
    const Eigen::Quaterniond q = ned_frd_of(Eigen::AngleAxisd(telemetry_.heading0(), Vec3::UnitZ()) * r_map);
    sp.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    const bool yaw_rate = flying && dialect_->takes_yaw_rate();
    sp.body_rates = {0, 0, static_cast<float>(yaw_rate ? -cmd.yaw_rate : 0.0)};  // FRD: clockwise positive
    sp.thrust = static_cast<float>(thrust);
    send(sp);
    ++setpoints_;
    thrust_applied_ = thrust;
    cos_tilt_applied_ = cos_tilt;
  }

  /// The executive's loop stalled: the autopilot lands by itself.
  bool failsafe(const std::string& why) override {
    std::lock_guard<std::mutex> l(m_);
    failsafe_ = true;
    failsafe_why_ = why;
    if (!dialect_) return false;
    CommandLong c;
    c.command = kCmdDoSetMode;
    c.param[0] = kModeFlagCustomModeEnabled;
    dialect_->land_params(c.param[1], c.param[2]);
    c.target_system = target_sys_;
    c.target_component = target_comp_;
    for (int i = 0; i < 3; ++i) send(c);  // no loop to repeat it: say it thrice
    return true;
  }

  FlightControllerStatus flight_controller() const override {
    std::lock_guard<std::mutex> l(m_);
    FlightControllerStatus s;
    s.reported = true;
    s.connected = hb_.seen;
    s.error = no_autopilot_;
    s.phase = "looking for the autopilot";
    s.link_ok = link_ok_ || !hb_.seen;  // lost only once it was there: before, connect_timeout rules
    s.armed = hb_.armed;
    s.mode = dialect_ ? dialect_->mode_name(hb_.custom_mode) : "";
    if (hs_) {
      s.in_control = hs_->in_control() && link_ok_ && !failsafe_;
      s.phase = Handshake::to_string(hs_->phase());
      s.yielded = hs_->phase() == Handshake::Phase::Yielded;
      if (hs_->phase() == Handshake::Phase::Failed) s.error = hs_->reason();
      if (s.yielded) s.reason = hs_->reason();
    }
    if (!s.link_ok)
      s.reason = "no HEARTBEAT from the autopilot for " + std::to_string(heartbeat_timeout_).substr(0, 4) + " s on " + url_;
    s.battery_voltage = telemetry_.battery_voltage();
    s.battery_remaining = telemetry_.battery_remaining();
    s.battery_low = (battery_land_v_ > 0 && std::isfinite(s.battery_voltage) && s.battery_voltage < battery_land_v_) ||
                    (battery_land_frac_ > 0 && s.battery_remaining >= 0 && s.battery_remaining < battery_land_frac_);
    if (sync_.offset()) s.clock_offset = *sync_.offset() * 1e-9;
    return s;
  }

  Iso3 lidar_extrinsic() const override { return extrinsic_; }
  const GroundTruthSource* ground_truth() const override { return sitl_truth_ ? &truth_ : nullptr; }

  Json report() const override {
    std::lock_guard<std::mutex> l(m_);
    const auto& c = parser_.counts();
    return {{"connection", url_},
            {"autopilot", dialect_ ? dialect_->name() : "none"},
            {"handshake", hs_ ? Handshake::to_string(hs_->phase()) : "not started"},
            {"handshake_reason", hs_ ? hs_->reason() : ""},
            {"frames_received", c.frames},
            {"bad_checksum", c.bad_checksum},
            {"unknown_messages", c.unknown},
            {"setpoints_sent", setpoints_},
            {"imu_delivered", imu_delivered_},
            {"imu_late_restamped", imu_late_},
            {"hover_thrust_estimate", thrust_.hover_thrust()},
            {"clock_offset_s", sync_.offset() ? *sync_.offset() * 1e-9 : 0.0},
            {"clock_rtt_ms", sync_.rtt() * 1e-6},
            {"failsafe", failsafe_why_}};
  }

 private:
  static constexpr double kMaxYawLead = 0.3;  ///< rad the yaw setpoint may run ahead of the heading

  template <class M>
  void send(const M& m) {
    link_->send(encode(m, sysid_, compid_, seq_++));
  }
  void send_heartbeat(int64_t now) {
    Heartbeat h;
    h.type = kMavTypeOnboardController;
    h.autopilot = kMavAutopilotInvalid;
    h.system_status = kMavStateActive;
    send(h);
    last_heartbeat_sent_ = now;
  }
  void send_heartbeat_every_second(int64_t now) {
    if (now - last_heartbeat_sent_ > 1'000'000'000) send_heartbeat(now);
  }
  void request_interval(uint32_t id, double hz) {
    CommandLong c;
    c.command = kCmdSetMessageInterval;
    c.param[0] = static_cast<float>(id);
    c.param[1] = hz > 0 ? static_cast<float>(1e6 / hz) : -1.0f;  // us; -1 stops it
    c.target_system = target_sys_;
    c.target_component = target_comp_;
    send(c);
  }

  void drain(int64_t now) {
    rx_.clear();
    link_->receive(rx_);
    parser_.feed(rx_.data(), rx_.size(), [&](const Frame& f) { on_frame(f, now); });
  }

  void on_frame(const Frame& f, int64_t now) {
    if (auto h = decode<Heartbeat>(f)) {
      // Only the autopilot's: a ground station or a camera beats too.
      if (h->autopilot == kMavAutopilotInvalid || h->type == kMavTypeGcs) return;
      if (target_sys_ != 0 && f.sysid != target_sys_) return;
      if (!hb_.seen) {
        target_sys_ = f.sysid;
        target_comp_ = f.compid;
        if (!dialect_) dialect_ = Dialect::of_heartbeat(h->autopilot);
        hs_.emplace(*dialect_, hs_config_);
      }
      hb_.seen = true;
      hb_.armed = h->base_mode & kModeFlagSafetyArmed;
      hb_.custom_mode = h->custom_mode;
      last_heartbeat_ = now;
      return;
    }
    if (target_sys_ != 0 && f.sysid != target_sys_) return;
    if (auto a = decode<CommandAck>(f)) {
      if (hs_) hs_->ack(*a, now * 1e-9, telemetry_.last_said());
      return;
    }
    if (auto t = decode<Timesync>(f)) {
      if (t->tc1 == 0) {  // the autopilot asks for our clock
        Timesync r;
        r.tc1 = now;
        r.ts1 = t->ts1;
        send(r);
      } else {
        sync_.answer(t->tc1, t->ts1, now);
      }
      return;
    }
    telemetry_.on_frame(f, now, sync_);
  }

  /// Off the ground by the autopilot's local position (0.2 m above where it
  /// started), else by the thrust: above 80 % of the hover estimate.
  bool airborne() const {
    if (auto s = telemetry_.local_state()) return s->pose.position.z() > 0.2;
    return thrust_applied_ > 0.8 * thrust_.hover_thrust();
  }

  /// The integral runs in the air, and on the ground only while climbing away.
  bool airborne_or_climbing(const AttitudeCommand& cmd) const { return airborne() || cmd.climb_rate > 0.1; }

  double climb_rate(int64_t now) {
    if (auto c = telemetry_.climb_rate(now)) return *c;
    return vz_integrated_;
  }

  void deliver_imu(double t_end, int64_t now, SensorSink& sink) {
    for (auto& [ns, imu] : telemetry_.take_imu()) {
      // The sink takes samples stamped in (previous t_end, t_end], in order.
      double t = static_cast<double>(ns - *epoch_) * 1e-9;
      if (t <= last_imu_t_ || t > t_end) {
        ++imu_late_;
        t = std::clamp(t, std::nextafter(last_imu_t_, 1e300), t_end);
      }
      if (t <= last_imu_t_) continue;
      const double dt = std::min(0.05, t - last_imu_t_);
      last_imu_t_ = imu.t = t;
      const double f_z = (telemetry_.attitude() * imu.specific_force).z();
      // Without the autopilot's vertical speed: the accelerometer's, leaking to zero.
      vz_integrated_ += dt * ((f_z - ClimbThrust::kG) - vz_integrated_ / kVzLeak);
      // Only in the air: on its gear the ground carries what the thrust does not.
      if (hs_ && hs_->in_control() && airborne()) thrust_.adapt(f_z, thrust_applied_, cos_tilt_applied_, dt);
      sink.on_imu(imu);
      ++imu_delivered_;
    }
    (void)now;
  }

  void watch_rc(int64_t now) {
    if (override_channel_ <= 0 || !hs_ || !hs_->in_control()) return;
    const uint16_t v = telemetry_.rc(override_channel_);
    if (v >= override_us_ && now - telemetry_.last_rc_ns() < 500'000'000)
      hs_->yield("the pilot's switch: RC channel " + std::to_string(override_channel_) + " at " + std::to_string(v) +
                 " us (override_threshold " + std::to_string(override_us_) + ")");
  }

  void keep_truth(int64_t now) {
    auto s = telemetry_.local_state();
    if (!s) return;
    s->t = static_cast<double>(static_cast<int64_t>(s->t * 1e9) - *epoch_) * 1e-9;
    if (truth_.history.empty() || s->t > truth_.history.back().t) truth_.history.push_back(*s);
    while (!truth_.history.empty() && truth_.history.front().t < s->t - 10.0) truth_.history.pop_front();
    (void)now;
  }

  static constexpr double kVzLeak = 1.0;  ///< s

  mutable std::mutex m_;
  Context* ctx_ = nullptr;
  std::string url_;
  std::unique_ptr<Link> link_;
  Parser parser_;
  std::vector<uint8_t> rx_;
  std::optional<Dialect> dialect_;
  std::optional<Handshake> hs_;
  Handshake::Config hs_config_;
  HeartbeatState hb_;
  Telemetry telemetry_;
  TimeSync sync_;
  ClimbThrust thrust_{ClimbThrustParams{}};
  AutopilotTruth truth_;
  std::vector<std::pair<uint32_t, double>> rates_;
  Iso3 extrinsic_ = Iso3::Identity();
  uint8_t sysid_ = 1, compid_ = 191, target_sys_ = 0, target_comp_ = 1, seq_ = 0;
  double connect_timeout_ = 10, heartbeat_timeout_ = 1.5;
  int override_channel_ = 0;
  uint16_t override_us_ = 1700;
  double battery_land_v_ = 0, battery_land_frac_ = 0;
  bool sitl_truth_ = false;
  std::optional<int64_t> epoch_;
  int64_t last_heartbeat_ = 0, last_heartbeat_sent_ = 0, last_timesync_sent_ = 0;
  bool link_ok_ = false;
  double last_imu_t_ = -1e300, last_cmd_t_ = 0, yaw_sp_ = 0;
  double vz_integrated_ = 0, thrust_applied_ = 0, cos_tilt_applied_ = 1;
  size_t setpoints_ = 0, imu_delivered_ = 0, imu_late_ = 0;
  bool failsafe_ = false;
  std::string failsafe_why_;
  bool streams_asked_ = false;  ///< the telemetry asked for, at the first heartbeat
  std::string no_autopilot_;    ///< set once connect_timeout passed without a heartbeat
};

ParamSchema schema() {
  return ParamSchema()
      .add_string("connection", "udp://:14540",
                  "udp://[HOST]:PORT (listen), udpout://HOST:PORT (send first) or serial:///dev/DEVICE[:BAUD]")
      .add_enum("autopilot", "auto", {"auto", "px4", "ardupilot"}, "auto: the autopilot's heartbeat says")
      .add_int("system_id", 1, "", 1, 255, "Kestrel's MAVLink system id (the vehicle's)")
      .add_int("component_id", 191, "", 1, 255, "Kestrel's component id (191: MAV_COMP_ID_ONBOARD_COMPUTER)")
      .add_int("target_system", 0, "", 0, 255, "the autopilot's system id; 0: the first autopilot that beats")
      .add_double("connect_timeout", 10.0, "s", 0.1, 600,
                  "wait this long for the autopilot's first heartbeat (the executive stands by; then the flight ends on the ground)")
      .add_double("heartbeat_timeout", 1.5, "s", 0.2, 30, "no autopilot heartbeat for this long: the link is lost")
      .add_double("offboard_preroll", 1.0, "s", 0.0, 10, "setpoints streamed before asking for the guided mode (PX4 needs them)")
      .add_double("command_retry", 0.5, "s", 0.05, 10, "repeat an unanswered mode or arming command this often")
      .add_double("handshake_timeout", 5.0, "s", 0.5, 60, "give up a mode change or arming after this long")
      .add_double("imu_rate", 100.0, "Hz", 0, 1000, "HIGHRES_IMU asked of the autopilot (0: its own default)")
      .add_double("attitude_rate", 100.0, "Hz", 0, 1000, "ATTITUDE_QUATERNION asked of the autopilot")
      .add_double("position_rate", 30.0, "Hz", 0, 1000, "LOCAL_POSITION_NED (its vertical speed closes the climb rate)")
      .add_double("rc_rate", 10.0, "Hz", 0, 100, "RC_CHANNELS (the pilot's override switch)")
      .add_double("hover_thrust", 0.5, "", 0.05, 0.95, "initial hover thrust estimate (0..1); it adapts in flight")
      .add_double("hover_adapt_time", 1.0, "s", 0.0, 60, "time constant of the hover thrust estimate (0: fixed)")
      .add_double("climb_gain", 3.3, "1/s", 0.1, 20, "vertical acceleration per m/s of climb-rate error (1/s: the controller's climb_lag)")
      .add_double("climb_integral", 1.0, "1/s^2", 0.0, 20, "its integral gain (drag, a payload)")
      .add_double("max_thrust", 0.9, "", 0.1, 1.0, "collective thrust limit (0..1)")
      .add_int("override_channel", 0, "", 0, 18, "RC channel of the safety pilot's takeover switch (0: none)")
      .add_int("override_threshold", 1700, "us", 900, 2200, "the switch takes over at or above this pulse width")
      .add_double("battery_land_voltage", 0.0, "V", 0.0, 100, "land below this battery voltage (0: not watched)")
      .add_double("battery_land_percent", 20.0, "%", 0.0, 100, "land below this battery charge (0: not watched)")
      .add_bool("sitl_truth", false, "SITL only: the autopilot's local position is the truth (never on a vehicle)")
      .add_vector("lidar_mount_xyz", {0, 0, 0}, "m", 3, -2, 2, "LiDAR position in base_link")
      .add_vector("lidar_mount_rpy", {0, 0, 0}, "rad", 3, -M_PI, M_PI, "LiDAR roll, pitch, yaw in base_link");
}

}  // namespace
}  // namespace kestrel::mavlink

KESTREL_PLUGIN(hardware, mavlink, "1.0.0", "A PX4 or ArduPilot autopilot over MAVLink 2 (UDP or serial)",
               kestrel::mavlink::MavlinkHardware, kestrel::mavlink::schema)
