#include "fault_injection.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace kestrel {
namespace {

using Clock = std::function<double()>;

/// A half-open window [at, at + duration) of simulated time.
struct Window {
  double at = 0, duration = 0;
  bool contains(double t) const { return t >= at && t < at + duration; }
};

Window window_of(const FaultSpec& f) {
  return {f.params.get_double("at"), f.params.has("duration") ? f.params.get_double("duration") : 0.0};
}

// Forwards the lifecycle of every decorator to the wrapped plugin.
template <class Slot>
class Forwarding : public Slot {
 public:
  explicit Forwarding(std::shared_ptr<Slot> inner) : inner_(std::move(inner)) {}
  void configure(const Params& params, Context& ctx) override { inner_->configure(params, ctx); }
  void activate() override { inner_->activate(); }
  void deactivate() override { inner_->deactivate(); }
  Json report() const override { return inner_->report(); }

 protected:
  std::shared_ptr<Slot> inner_;
};

// A hardware decorator: everything but advance() goes to the wrapped plugin.
class ForwardingHardware : public Forwarding<Hardware> {
 public:
  using Forwarding::Forwarding;
  void command(const AttitudeCommand& cmd) override { inner_->command(cmd); }
  Iso3 lidar_extrinsic() const override { return inner_->lidar_extrinsic(); }
  const GroundTruthSource* ground_truth() const override { return inner_->ground_truth(); }
  Pose initial_pose() const override { return inner_->initial_pose(); }
  bool finished() const override { return inner_->finished(); }
  bool failsafe(const std::string& why) override { return inner_->failsafe(why); }
};

/// The flight controller's clock steps (a time-sync jump): every IMU sample
/// stamped `at` or later is stamped `offset` later (earlier, when negative).
struct ClockJump {
  double at = std::numeric_limits<double>::infinity();
  double offset = 0.0;
};

// LiDAR dropout, IMU NaN and the IMU's clock jump: a sensor sink between the hardware and the executive.
class FaultyHardware final : public ForwardingHardware, private SensorSink {
 public:
  FaultyHardware(std::shared_ptr<Hardware> inner, Window lidar_off, Window imu_nan, ClockJump jump = {})
      : ForwardingHardware(std::move(inner)), lidar_off_(lidar_off), imu_nan_(imu_nan), jump_(jump) {}
  void advance(double t_end, SensorSink& sink) override {
    out_ = &sink;
    inner_->advance(t_end, *this);
  }

 private:
  void on_scan(ScanPtr scan) override {
    if (!lidar_off_.contains(scan->end_time())) out_->on_scan(std::move(scan));
  }
  void on_scan_progress(const ScanProgress& p) override {
    if (!lidar_off_.contains(p.stamp + p.period)) out_->on_scan_progress(p);
  }
  void on_imu(const ImuSample& imu) override {
    if (!imu_nan_.contains(imu.t) && imu.t < jump_.at) return out_->on_imu(imu);
    ImuSample bad = imu;
    if (imu.t >= jump_.at) bad.t += jump_.offset;
    if (imu_nan_.contains(imu.t)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      bad.specific_force = Vec3::Constant(nan);
      bad.angular_velocity = Vec3::Constant(nan);
    }
    out_->on_imu(bad);
  }
  Window lidar_off_, imu_nan_;
  ClockJump jump_;
  SensorSink* out_ = nullptr;
};

// An odometry decorator: everything but on_scan() goes to the wrapped plugin.
class ForwardingOdometry : public Forwarding<Odometry> {
 public:
  using Forwarding::Forwarding;
  void on_scan_progress(const ScanProgress& p) override { inner_->on_scan_progress(p); }
  void on_imu(const ImuSample& imu) override { inner_->on_imu(imu); }
  bool deskewed_last_scan(const Scan& scan, std::vector<Vec3f>* points) const override {
    return inner_->deskewed_last_scan(scan, points);
  }
};

// Odometry divergence: from `at` on, every pose is off by `offset`.
class DivergingOdometry final : public ForwardingOdometry {
 public:
  DivergingOdometry(std::shared_ptr<Odometry> inner, double at, Vec3 offset)
      : ForwardingOdometry(std::move(inner)), at_(at), offset_(offset) {}
  std::optional<OdometryEstimate> on_scan(const Scan& scan) override {
    auto e = inner_->on_scan(scan);
    if (e && e->t >= at_) e->pose.position += offset_;
    return e;
  }

 private:
  double at_;
  Vec3 offset_;
};

// An odometry that sticks: in the window, every estimate repeats the pose of
// the first one in it, fresh stamps and all, unflagged. What a scan matcher
// does in a featureless corridor, converged on the map it built itself.
class StuckOdometry final : public ForwardingOdometry {
 public:
  StuckOdometry(std::shared_ptr<Odometry> inner, Window w) : ForwardingOdometry(std::move(inner)), w_(w) {}
  std::optional<OdometryEstimate> on_scan(const Scan& scan) override {
    auto e = inner_->on_scan(scan);
    if (!e || !w_.contains(e->t)) return e;
    if (!held_) held_ = e->pose;
    e->pose = *held_;
    e->degenerate = false;
    return e;
  }

 private:
  Window w_;
  std::optional<Pose> held_;
};

// An odometry that slips: in the window every pose falls behind the one the
// odometry gave, by half `deceleration` times the time since the window
// began, squared, along the horizontal direction it was moving in; fresh
// and unflagged. What a scan matcher does that a tunnel's walls hold back
// a little more with every sweep: under each response window's limit.
class SlippingOdometry final : public ForwardingOdometry {
 public:
  SlippingOdometry(std::shared_ptr<Odometry> inner, Window w, double deceleration)
      : ForwardingOdometry(std::move(inner)), w_(w), deceleration_(deceleration) {}
  std::optional<OdometryEstimate> on_scan(const Scan& scan) override {
    auto e = inner_->on_scan(scan);
    if (!e) return e;
    if (!w_.contains(e->t)) {
      if (e->t < w_.at) before_ = e->pose.position;
      return e;
    }
    if (!direction_) {
      Vec3 d = e->pose.position - before_.value_or(e->pose.position);
      d.z() = 0;
      direction_ = d.norm() > 1e-6 ? Vec3(d.normalized()) : Vec3(Vec3::UnitX());
    }
    const double tau = e->t - w_.at;
    e->pose.position -= *direction_ * (0.5 * deceleration_ * tau * tau);
    e->degenerate = false;
    return e;
  }

 private:
  Window w_;
  double deceleration_;
  std::optional<Vec3> before_, direction_;
};

// A planner that fails (no solution) or overruns its budget (nothing usable in time).
class FailingPlanner final : public Forwarding<Planner> {
 public:
  FailingPlanner(std::shared_ptr<Planner> inner, Clock clock, Window w, PlanStatus status)
      : Forwarding(std::move(inner)), clock_(std::move(clock)), w_(w), status_(status) {}
  PlanResult plan(const PlanRequest& rq) override {
    if (!w_.contains(clock_())) return inner_->plan(rq);
    PlanResult r;
    r.status = status_;
    r.reason = status_ == PlanStatus::Timeout ? "injected fault: the planner exceeded its time budget"
                                              : "injected fault: the planner found no solution";
    return r;
  }

 private:
  Clock clock_;
  Window w_;
  PlanStatus status_;
};

// The estimator stops: every state in the window is invalid, as a filter
// that has diverged and says so, or one that no longer answers in time.
class StaleEstimation final : public Forwarding<Estimation> {
 public:
  StaleEstimation(std::shared_ptr<Estimation> in, Window w) : Forwarding(std::move(in)), w_(w) {}
  void on_imu(const ImuSample& imu) override { inner_->on_imu(imu); }
  void on_odometry(const OdometryEstimate& odom) override { inner_->on_odometry(odom); }
  VehicleState state(double t) override {
    VehicleState s = inner_->state(t);
    if (w_.contains(t)) s.valid = false;
    return s;
  }
  EstimatorHealth health() const override { return inner_->health(); }
 private:
  Window w_;
};

// A plugin that throws from its step calls for a while (not from its lifecycle).
// A step call that throws in its window (plugin_throw) or, with `hang` > 0,
// the first call in it that does not return for `hang` seconds of wall time
// (plugin_hang): the loop stalls, which only the watchdog can see.
struct Misbehaviour {
  Clock clock;
  Window w;
  std::string slot;
  double hang = 0.0;
  std::shared_ptr<std::atomic<bool>> hung = std::make_shared<std::atomic<bool>>(false);
  void maybe_misbehave() const {
    if (!w.contains(clock())) return;
    if (hang <= 0) throw std::runtime_error("injected fault: " + slot + " step threw");
    if (!hung->exchange(true)) std::this_thread::sleep_for(std::chrono::duration<double>(hang));
  }
};

class ThrowingOdometry final : public ForwardingOdometry {
 public:
  ThrowingOdometry(std::shared_ptr<Odometry> in, Misbehaviour th) : ForwardingOdometry(std::move(in)), th_(std::move(th)) {}
  std::optional<OdometryEstimate> on_scan(const Scan& scan) override { th_.maybe_misbehave(); return inner_->on_scan(scan); }
 private:
  Misbehaviour th_;
};

class ThrowingMapping final : public Forwarding<Mapping> {
 public:
  ThrowingMapping(std::shared_ptr<Mapping> in, Misbehaviour th) : Forwarding(std::move(in)), th_(std::move(th)) {}
  void insert(const RegisteredScan& scan) override { th_.maybe_misbehave(); inner_->insert(scan); }
  ObstacleMapPtr obstacles() const override { return inner_->obstacles(); }
  void counts(size_t* occupied, size_t* free) const override { inner_->counts(occupied, free); }
 private:
  Misbehaviour th_;
};

class ThrowingEstimation final : public Forwarding<Estimation> {
 public:
  ThrowingEstimation(std::shared_ptr<Estimation> in, Misbehaviour th) : Forwarding(std::move(in)), th_(std::move(th)) {}
  void on_imu(const ImuSample& imu) override { inner_->on_imu(imu); }
  void on_odometry(const OdometryEstimate& odom) override { inner_->on_odometry(odom); }
  VehicleState state(double t) override { th_.maybe_misbehave(); return inner_->state(t); }
  EstimatorHealth health() const override { return inner_->health(); }
 private:
  Misbehaviour th_;
};

class ThrowingPlanner final : public Forwarding<Planner> {
 public:
  ThrowingPlanner(std::shared_ptr<Planner> in, Misbehaviour th) : Forwarding(std::move(in)), th_(std::move(th)) {}
  PlanResult plan(const PlanRequest& rq) override { th_.maybe_misbehave(); return inner_->plan(rq); }
 private:
  Misbehaviour th_;
};

class ThrowingTracker final : public Forwarding<Tracker> {
 public:
  ThrowingTracker(std::shared_ptr<Tracker> in, Misbehaviour th) : Forwarding(std::move(in)), th_(std::move(th)) {}
  void set_trajectory(const Trajectory& tr, double yaw) override { inner_->set_trajectory(tr, yaw); }
  TrackingOutput step(const VehicleState& s, double t) override { th_.maybe_misbehave(); return inner_->step(s, t); }
  void clear() override { inner_->clear(); }
 private:
  Misbehaviour th_;
};

class ThrowingController final : public Forwarding<Controller> {
 public:
  ThrowingController(std::shared_ptr<Controller> in, Misbehaviour th) : Forwarding(std::move(in)), th_(std::move(th)) {}
  AttitudeCommand step(const VehicleState& s, const Waypoint& g, double t) override {
    th_.maybe_misbehave();
    return inner_->step(s, g, t);
  }
  Json debug() const override { return inner_->debug(); }
 private:
  Misbehaviour th_;
};

// The hardware's link failing: advance() throws (no sensors, no time passes
// for the executive's view of it) until the window ends.
class ThrowingHardware final : public ForwardingHardware {
 public:
  ThrowingHardware(std::shared_ptr<Hardware> in, Misbehaviour th) : ForwardingHardware(std::move(in)), th_(std::move(th)) {}
  void advance(double t_end, SensorSink& sink) override {
    th_.maybe_misbehave();
    inner_->advance(t_end, sink);
  }
 private:
  Misbehaviour th_;
};

void wrap_misbehaving(Pipeline& p, Misbehaviour th) {
  const std::string& s = th.slot;
  if (s == "hardware") p.hardware = std::make_shared<ThrowingHardware>(p.hardware, th);
  else if (s == "odometry") p.odometry = std::make_shared<ThrowingOdometry>(p.odometry, th);
  else if (s == "mapping") p.mapping = std::make_shared<ThrowingMapping>(p.mapping, th);
  else if (s == "estimation") p.estimation = std::make_shared<ThrowingEstimation>(p.estimation, th);
  else if (s == "planning") p.planner = std::make_shared<ThrowingPlanner>(p.planner, th);
  else if (s == "tracking") p.tracker = std::make_shared<ThrowingTracker>(p.tracker, th);
  else if (s == "control") p.controller = std::make_shared<ThrowingController>(p.controller, th);
  else throw std::invalid_argument("plugin_throw: no such slot '" + s + "'");
}

}  // namespace

void inject_faults(const PipelineConfig& cfg, const Clock& clock, Pipeline& p) {
  if (cfg.faults.empty()) return;
  for (const FaultSpec& f : cfg.faults) {
    const Window w = window_of(f);
    if (f.type == "lidar_dropout") p.hardware = std::make_shared<FaultyHardware>(p.hardware, w, Window{});
    else if (f.type == "imu_nan") p.hardware = std::make_shared<FaultyHardware>(p.hardware, Window{}, w);
    else if (f.type == "clock_jump")
      p.hardware = std::make_shared<FaultyHardware>(p.hardware, Window{}, Window{}, ClockJump{w.at, f.params.get_double("offset")});
    else if (f.type == "odometry_jump") {
      const auto& o = f.params.get_vector("offset");
      p.odometry = std::make_shared<DivergingOdometry>(p.odometry, w.at, Vec3(o[0], o[1], o[2]));
    } else if (f.type == "odometry_stuck") p.odometry = std::make_shared<StuckOdometry>(p.odometry, w);
    else if (f.type == "odometry_slip")
      p.odometry = std::make_shared<SlippingOdometry>(p.odometry, w, f.params.get_double("deceleration"));
    else if (f.type == "planner_fail") p.planner = std::make_shared<FailingPlanner>(p.planner, clock, w, PlanStatus::NoSolution);
    else if (f.type == "planner_overrun") p.planner = std::make_shared<FailingPlanner>(p.planner, clock, w, PlanStatus::Timeout);
    else if (f.type == "plugin_throw") wrap_misbehaving(p, Misbehaviour{clock, w, f.params.get_string("slot")});
    else if (f.type == "plugin_hang")
      wrap_misbehaving(p, Misbehaviour{clock, Window{w.at, 1e9}, f.params.get_string("slot"), f.params.get_double("hang")});
    else if (f.type == "estimator_stale") p.estimation = std::make_shared<StaleEstimation>(p.estimation, w);
    else throw std::invalid_argument("unknown fault type '" + f.type + "'");  // the config's schema prevents this
  }
  p.by_slot = {{"hardware", p.hardware}, {"odometry", p.odometry}, {"mapping", p.mapping},
               {"estimation", p.estimation}, {"planning", p.planner}, {"tracking", p.tracker},
               {"control", p.controller}};
}

}  // namespace kestrel
