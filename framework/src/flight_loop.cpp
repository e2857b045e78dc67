#include "flight_loop.hpp"
#include "flight_records.hpp"

#include "kestrel/isolated_returns.hpp"
#include "kestrel/mixed_pixels.hpp"
#include "kestrel/stop_signal.hpp"
#include "kestrel/thread_nice.hpp"

#include <pthread.h>
#include <csignal>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <iostream>
#include <sstream>
#include <thread>

namespace kestrel {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

long ticks_of(double rate, double dt) { return std::max(1L, std::lround(1.0 / (rate * dt))); }

Json vec(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// The odometry's position sd along its weakest direction, for the
// supervisor's degeneracy bound; NaN when it reports none (an all-zero or
// broken covariance is no claim that the pose is known).
double weakest_position_sd(const Mat6& cov) {
  const Mat3 P = cov.topLeftCorner<3, 3>();
  if (!P.allFinite() || !(P.trace() > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double largest = Eigen::SelfAdjointEigenSolver<Mat3>(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  return std::sqrt(std::max(largest, 0.0));
}

bool finite_state(const VehicleState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && all_finite(s.orientation);
}

// CPU time of the calling thread, s.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

LandingSpotConfig landing_spot_config(const Params& supervisor) {
  LandingSpotConfig c;
  c.search_radius = supervisor.get_double("landing_search_radius");
  c.clearance = supervisor.get_double("landing_clearance");
  c.relocate_timeout = supervisor.get_double("landing_relocate_timeout");
  return c;
}

// The loop's stack, touched once before flight (locked by mlockall, it then
// stays): 256 KiB, far more than a step uses. Only written: the writes are the point.
__attribute__((noinline)) void prefault_stack() {
  constexpr size_t kBytes = 256 * 1024;
  [[maybe_unused]] volatile char stack[kBytes];
  for (size_t i = 0; i < kBytes; i += 4096) stack[i] = 0;
}

// VmLck of this process [KiB] (0 when it cannot be read): whether mlockall
// took effect, which a sanitizer's interceptor can quietly prevent.
long locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  long kib = 0;
  while (status >> key)
    if (key == "VmLck:") {
      status >> kib;
      return kib;
    }
  return 0;
}

// The level hover command the vehicle falls back to when nothing better is known.
AttitudeCommand hover_command(double t) {
  AttitudeCommand c;
  c.t = t;
  return c;
}

}  // namespace

FlightLoop::FlightLoop(const PipelineConfig& cfg, const RunOptions& opts, Pipeline& p, Recorder* rec,
                       std::atomic<double>* clock)
    : cfg_(cfg), opts_(opts), p_(p), rec_(rec), clock_(clock), sup_(cfg.supervisor),
      mission_(cfg.mission, p.hardware->initial_pose()),
      odometry_worker_(!p.contexts.at("odometry")->reads_ground_truth()),
      mapping_worker_(!p.contexts.at("mapping")->reads_ground_truth(), background_nice(cfg, opts)),
      planning_worker_(!p.contexts.at("planning")->reads_ground_truth(), background_nice(cfg, opts)),
      land_detector_(LandDetector::Config{}, cfg.supervisor.get_double("land_speed")),
      approach_(landing_spot_config(cfg.supervisor)) {
  dt_ = cfg.timing.get_double("step");
  est_ticks_ = ticks_of(cfg.rates.estimator, dt_);
  trk_ticks_ = ticks_of(cfg.rates.tracker, dt_);
  plan_ticks_ = ticks_of(cfg.rates.planner, dt_);
  ctrl_ticks_ = ticks_of(cfg.rates.controller, dt_);
  mixed_pixel_angle_ = cfg.scan_filter.get_double("mixed_pixel_angle") * M_PI / 180.0;
  isolated_.min_neighbours = int(cfg.scan_filter.get_int("isolated_neighbours"));
  isolated_.radius_factor = cfg.scan_filter.get_double("isolated_radius_factor");
  isolated_.min_radius = cfg.scan_filter.get_double("isolated_min_radius");
  brake_acceleration_ = cfg.supervisor.get_double("brake_acceleration");
  imu_timeout_ = cfg.supervisor.get_double("imu_timeout");
  scan_rate_ = SensorRateCheck("scan", cfg.rates.scan);
  imu_rate_ = SensorRateCheck("imu", cfg.rates.imu);
  measured_ = charged_measured(cfg, opts);
  initial_ = p.hardware->initial_pose();
  T_map_odom_ = initial_.iso();
  T_base_lidar_ = p.hardware->lidar_extrinsic();
  map_ = make_empty_obstacle_map();
  hold_p_ = initial_.position;
  VehicleState s0;
  s0.orientation = initial_.orientation;
  hold_yaw_ = s0.yaw();
  waypoint_ = {0.0, hold_p_, hold_yaw_};
  state_.position = initial_.position;
  state_.orientation = initial_.orientation;
}

double FlightLoop::charge(double fixed, double measured) const { return measured_ ? measured : fixed; }

void FlightLoop::warn_config(double t, const std::string& msg) {
  std::cerr << "\n[warn] " << msg << "\n";
  record_log(rec_, t, "warn", "executive", msg);
  observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Warn, "executive", msg); });
}

void FlightLoop::handle_sensors(double t) {
  for (const ImuSample& imu : imus_) {
    // A sample stamped further ahead of the loop's clock than the IMU
    // watchdog's timeout (the flight controller's clock jumped) would keep
    // the watchdog content for as long as the jump, while the estimator
    // refuses it: it counts as no sample, so the watchdog trips (configs/faults/clock_jump.yaml).
    const bool ahead = imu.t > t + imu_timeout_;
    if (ahead && imu_ahead_++ == 0) {
      std::ostringstream msg;
      msg << std::fixed << std::setprecision(3) << "IMU sample stamped " << imu.t << " s, " << imu.t - t
          << " s ahead of the loop's clock (more than imu_timeout): rejected, as every such sample";
      record_log(rec_, t, "error", "hardware", msg.str());
      observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Error, "hardware", msg.str()); });
    }
    const bool ok = std::isfinite(imu.t) && !ahead && imu.specific_force.allFinite() &&
                    imu.angular_velocity.allFinite() && all_finite(imu.orientation);
    sup_.imu(imu.t, ok);
    if (!ok) continue;
    sup_.imu_motion(imu);
    if (auto w = imu_rate_.sample(imu.t)) warn_config(t, *w);
    guarded(t, "estimation", [&] { p_.estimation->on_imu(imu); });
    odometry_imu_calls_.push_back(odometry_worker_.post(t, [this, imu] { p_.odometry->on_imu(imu); }));
    if (rec_) {
      const Vec3& f = imu.specific_force;
      const Vec3& w = imu.angular_velocity;
      const Quat& q = imu.orientation;
      rec_->write_record(kImuRecord, imu.t, {f.x(), f.y(), f.z(), w.x(), w.y(), w.z(), q.w(), q.x(), q.y(), q.z()});
    }
  }
  imus_.clear();
  finish_odometry_calls(t, false);
  for (ScanPtr& scan : scans_) {
    if (auto w = scan_rate_.sample(scan->stamp)) warn_config(t, *w);
    // Odometry first: it is what the controller waits for; recording and the
    // console take the scan while it runs.
    // The estimator's state as the odometry's prior, in the odometry's frame.
    std::optional<VehicleState> prior;
    if (state_.valid) {
      const Iso3 T_odom_map = T_map_odom_.inverse();
      VehicleState s = state_;
      s.position = T_odom_map * state_.position;
      s.velocity = T_odom_map.rotation() * state_.velocity;
      s.acceleration = T_odom_map.rotation() * state_.acceleration;
      s.orientation = Quat(T_odom_map.rotation()) * state_.orientation;
      prior = s;
    }
    PendingOdometry po{post<std::optional<OdometryEstimate>>(odometry_worker_, t,
                                                             [this, scan, prior](std::optional<OdometryEstimate>& est) {
                                                               if (prior) p_.odometry->on_state(*prior);
                                                               est = p_.odometry->on_scan(*scan);
                                                             }),
                       scan, since(wall0_)};
    pending_odom_.push_back(std::move(po));
    if (rec_) rec_->write_scan(scan);
    observe([&](FlightObserver& o) { o.on_scan(t, scan); });  // operator console
  }
  scans_.clear();
}

void FlightLoop::on_scan_progress(const ScanProgress& p) {
  guarded(clock_->load(std::memory_order_relaxed), "odometry", [&] { p_.odometry->on_scan_progress(p); });
}

// The IMU samples odometry has taken: a throw there is reported like any other.
void FlightLoop::finish_odometry_calls(double t, bool wait) {
  while (!odometry_imu_calls_.empty()) {
    std::future<void>& f = odometry_imu_calls_.front();
    if (!wait && f.wait_for(std::chrono::seconds(0)) != std::future_status::ready) break;
    guarded(t, "odometry", [&] { f.get(); });
    odometry_imu_calls_.pop_front();
  }
}

void FlightLoop::deliver_odometry(double t) {
  while (!pending_odom_.empty() && arrived(pending_odom_.front().call, "odometry", t)) {
    PendingOdometry po = std::move(pending_odom_.front());
    pending_odom_.pop_front();
    const bool took = guarded(t, "odometry", [&] { po.call.done.get(); });
    p_.contexts.at("odometry")->flush_deferred_logs(po.call.t);  // its IMU calls' and this sweep's
    if (!took) {
      ++odom_rejected_;
      continue;
    }
    if (!*po.call.out) continue;  // no pose for this sweep (still starting up)
    OdometryEstimate e = **po.call.out;
    const Iso3 T_map_base = T_map_odom_ * e.pose.iso();
    e.pose = Pose::from_iso(T_map_base);
    const bool finite = e.pose.position.allFinite() && all_finite(e.pose.orientation) && e.covariance.allFinite();
    if (!finite) {
      ++odom_rejected_;
      record_log(rec_, t, "error", "odometry", "non-finite pose rejected");
      continue;
    }
    // A jump: farther from the last accepted pose than the vehicle can have
    // flown since (its estimated speed plus 1 m/s of doubt) plus the margin.
    const double allowed = cfg_.supervisor.get_double("odometry_jump") + (state_.velocity.norm() + 1.0) * (e.t - last_odom_t_);
    if (last_odom_p_ && (e.pose.position - *last_odom_p_).norm() > allowed) {
      sup_.raise(t, Fault::OdometryJump, "odometry jumped " + std::to_string((e.pose.position - *last_odom_p_).norm()) + " m");
      ++odom_rejected_;
      record_log(rec_, t, "error", "odometry", "pose jump rejected");
      continue;
    }
    last_odom_p_ = e.pose.position;
    last_odom_t_ = e.t;
    sup_.odometry(t, true, e.degenerate, weakest_position_sd(e.covariance));
    guarded(t, "estimation", [&] { p_.estimation->on_odometry(e); });
    if (rec_) {
      const Quat& q = e.pose.orientation;
      const Vec3& p = e.pose.position;
      rec_->write_record(kOdometryRecord, e.t,
                         {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z(), e.degenerate ? 1.0 : 0.0, t});
    }
    if (const GroundTruthSource* gt = p_.hardware->ground_truth()) {
      const TruthState then = gt->truth_at(e.t);
      metrics_.odometry(e.pose, then);
      // The map is built in the odometry's frame: judged against the world
      // as the vehicle's current error places it, its drift is no phantom.
      T_world_map_ = then.pose.iso() * e.pose.iso().inverse();
    }
    // Mapping, with the registered pose of the sweep, on the mapping worker.
    const Iso3 T_map_lidar = T_map_base * T_base_lidar_;
    pending_maps_.push_back(post<ObstacleMapPtr>(mapping_worker_, t, [this, T_map_lidar, scan = po.scan](ObstacleMapPtr& snap) {
      RegisteredScan rs;
      rs.t = scan->end_time();
      rs.origin = T_map_lidar.translation();
      const Eigen::Matrix3f R = T_map_lidar.rotation().cast<float>();
      const Eigen::Vector3f tr = T_map_lidar.translation().cast<float>();
      const std::vector<uint8_t> mixed = mixed_pixels(*scan, mixed_pixel_angle_);
      const std::vector<uint8_t> isolated = isolated_returns(*scan, isolated_);
      rs.points.reserve(scan->points.size());
      for (size_t i = 0; i < scan->points.size(); ++i) {
        if (mixed[i] || isolated[i]) continue;
        const LidarPoint& lp = scan->points[i];
        rs.points.push_back(R * Vec3f(lp.x, lp.y, lp.z) + tr);
      }
      p_.mapping->insert(rs);
      snap = p_.mapping->obstacles();
      // The guard asks every map for distances: a lazily built index is built
      // here, off the loop's thread.
      if (snap) snap->distance(rs.origin);
    }));
    if (opts_.realtime) last_scan_wall_ = po.received_wall;
  }
  while (!pending_maps_.empty() && arrived(pending_maps_.front(), "mapping", t)) {
    Call<ObstacleMapPtr> mc = std::move(pending_maps_.front());
    pending_maps_.pop_front();
    const bool took = guarded(t, "mapping", [&] { mc.done.get(); });
    p_.contexts.at("mapping")->flush_deferred_logs(mc.t);
    if (!took || !*mc.out) continue;
    map_ = *mc.out;
    if (const GroundTruthSource* gt = p_.hardware->ground_truth(); gt && map_truth_.due(t))
      map_truth_.add(check_map_truth(*map_, *gt, T_world_map_, gt->truth().pose.position));
    guard_trajectory(t);
    observe([&](FlightObserver& o) { o.on_map(t, map_); });  // operator console
    // The obstacle map now and then, for the report's top-down view.
    constexpr double kMapRecordPeriod = 5.0;
    if (rec_ && t - last_map_record_ >= kMapRecordPeriod) {
      last_map_record_ = t;
      // Tens of thousands of centres: encoded on the recorder's thread, from
      // the immutable snapshot, not in a control step.
      rec_->write_later("map", t, [map = map_] {
        Json c = Json::array();
        const auto& centres = map->centres();
        const size_t step = std::max<size_t>(1, centres.size() / 20000);
        for (size_t i = 0; i < centres.size(); i += step)
          c.push_back({std::round(centres[i].x() * 100) / 100, std::round(centres[i].y() * 100) / 100,
                       std::round(centres[i].z() * 100) / 100});
        return Json{{"resolution", map->resolution()}, {"count", centres.size()}, {"centres", c}};
      });
    }
  }
}

void FlightLoop::maybe_plan(double t, bool from_current_state) {
  if (pending_plan_ || async_running_) return;
  const double t_plan0 = std::max(cfg_.slots.at("planning").latency, dt_);
  // Nothing left to replan: the rest of the trajectory is shorter than t_plan and ends at the goal.
  if (!from_current_state && !trajectory_.empty() &&
      trajectory_.end_time() - track_.trajectory_time <= t_plan0 &&
      (trajectory_.sample(trajectory_.end_time()).p - goal_).norm() < 0.3)
    return;
  PendingPlan pp;
  PlanRequest& rq = pp.request;
  const double t_plan = std::max(cfg_.slots.at("planning").latency, dt_);
  if (from_current_state || trajectory_.empty()) {
    rq.start_time = t + t_plan;
    rq.start.p = state_.position + state_.velocity * t_plan;
    rq.start.v = state_.velocity;
    pp.splice = false;
  } else {
    // Paper 3.F: start t_plan ahead of the current waypoint; keep what comes before.
    rq.start_time = std::min(track_.trajectory_time + t_plan, trajectory_.end_time());
    rq.start = trajectory_.sample(rq.start_time);
    pp.splice = true;
  }
  rq.map = map_;
  rq.bounds = sup_.planning_bounds(rq.start.p);
  move_refused_goal(t, rq.bounds);
  rq.goal = goal_;
  rq.time_budget = t_plan;
  rq.deterministic = !measured_;
  pp.generation = plan_generation_;
  last_request_from_current_ = !pp.splice;
  // On the planning worker of a fixed-charge simulation (nice 19, behind the
  // odometry) the wall time says how long the plan waited for a core, not
  // what it cost: there the plan's time is its thread's CPU time.
  const bool cpu_time = !measured_;
  auto work = [this, pp, t, cpu_time]() mutable {
    pin_clock(&t);  // the planner reads the time it was asked at, also on its own thread
    const auto w0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    try {
      pp.result = p_.planner->plan(pp.request);
    } catch (const std::exception& e) {
      pp.result.status = PlanStatus::Error;
      pp.result.reason = std::string("planner threw: ") + e.what();
    }
    pp.result.stats.plan_time_s = cpu_time ? thread_cpu_seconds() - c0 : since(w0);
    pin_clock(nullptr);
    return pp;
  };
  if (opts_.realtime) {
    // Off the control path: a slow plan never delays a control step, and
    // it runs at normal priority (it would inherit the loop's SCHED_FIFO).
    async_plan_ = std::async(std::launch::async, [work]() mutable {
      leave_realtime_this_thread();
      name_this_thread("kestrel-plan");
      return work();
    });
    async_running_ = true;
    return;
  }
  if (!measured_) {
    // Due after the slot's latency whatever it takes (the planner spends the
    // work its budget stands for, not the clock): it runs on the planning
    // worker meanwhile. A plan dropped before it is due is still computed
    // there, as it was on the loop's thread, and its result thrown away.
    pp.due = t + cfg_.slots.at("planning").latency;
    pp.out = std::make_shared<PlanResult>();
    pp.done = std::make_shared<std::future<void>>(
        planning_worker_.post(t, [out = pp.out, work]() mutable { *out = work().result; }));
    pending_plan_ = std::move(pp);
    return;
  }
  pp = work();
  pp.due = t + charge(cfg_.slots.at("planning").latency, pp.result.stats.plan_time_s);
  pending_plan_ = std::move(pp);
}

// Holding because the planner failed: it keeps trying from where the vehicle
// hovers, so that a planner that recovers lets the mission go on.
bool FlightLoop::retrying_plan() const {
  return modes_.mode() == FlightMode::Hold && sup_.active(Fault::PlannerFailing);
}

void FlightLoop::deliver_plan(double t) {
  if (async_running_ && async_plan_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    pending_plan_ = async_plan_.get();
    pending_plan_->due = t;
    async_running_ = false;
  }
  if (!pending_plan_ || pending_plan_->due > t + 1e-9) return;
  PendingPlan pp = std::move(*pending_plan_);
  pending_plan_.reset();
  if (pp.done) {
    if (pp.done->wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      const auto w0 = Clock::now();
      pp.done->wait();
      waited_["planning"] += since(w0);
    }
    pp.done->get();  // the planner's throws are caught in the call itself
    pp.result = std::move(*pp.out);
  }
  p_.contexts.at("planning")->flush_deferred_logs(t);  // this plan's, and any dropped one's before it
  const bool ok = usable(pp.result.status) && !pp.result.trajectory.empty();
  metrics_.plan(pp.result.stats.plan_time_s, ok);
  // A plan for a goal the mission has left behind neither counts nor flies.
  const bool current = (following_ || retrying_plan()) && (pp.request.goal - goal_).norm() < 1e-6;
  if (current) sup_.plan(t, ok);
  if (rec_) {
    rec_->write_record(kPlanTimingRecord, t, {pp.result.stats.plan_time_s});
    // The plan's samples and its JSON are made on the recorder's thread, from
    // a copy of the plan (one a second: the copy is the loop's only cost).
    rec_->write_later("plan", t, [status = to_string(pp.result.status), reason = pp.result.reason,
                                  expansions = pp.result.stats.expansions, start_time = pp.request.start_time,
                                  start = pp.request.start.p, goal = pp.request.goal, splice = pp.splice,
                                  trajectory = pp.result.trajectory] {
      Json pts = Json::array();
      for (const Vec3& q : trajectory.sample_positions(0.1)) pts.push_back(vec(q));
      return Json{{"status", status}, {"reason", reason}, {"expansions", expansions}, {"start_time", start_time},
                  {"start", vec(start)}, {"goal", vec(goal)}, {"splice", splice}, {"points", pts}};
    });
  }
  if (pp.generation != plan_generation_) return;  // overtaken by the guard's own request
  if (!ok || !current) return;
  // In hold the plan only proves the planner works again; the mission resumes afresh.
  if (!nominal(modes_.mode())) return;
  // A replan whose start lies behind the vehicle's commitment is dropped.
  trajectory_ = pp.splice && !trajectory_.empty() ? trajectory_.spliced(pp.result.trajectory) : pp.result.trajectory;
  guarded(t, "tracking", [&] { p_.tracker->set_trajectory(trajectory_, plan_yaw_); });
  path_ = trajectory_.sample_positions(0.05);
  observe([&](FlightObserver& o) { o.on_plan(t, path_); });  // operator console
  observed_path_empty_ = path_.empty();
  guard_replanning_ = braking_ = false;
  guard_trajectory(t);  // planned on an older map than the newest
}

void FlightLoop::start_watchdog() {
  // Both are read (and so both checked) whichever clock flies.
  const double realtime_timeout = cfg_.supervisor.get_double("watchdog_timeout");
  const double simulated_timeout = cfg_.supervisor.get_double("watchdog_timeout_simulated");
  const double timeout = opts_.realtime ? realtime_timeout : simulated_timeout;
  watchdog_ = std::make_unique<LoopWatchdog>(timeout, [this](const char* where, double stalled) {
    std::ostringstream msg;
    msg << std::fixed << std::setprecision(1) << "the loop has not stepped for " << stalled << " s (in its " << where
        << " call): ";
    // On the watchdog's thread: the loop (and the supervisor on it) may never come back.
    const bool flown = p_.hardware->failsafe(msg.str() + "the hardware's own failsafe flies the vehicle");
    msg << (flown ? "the hardware's own failsafe flies the vehicle" : "the hardware has no failsafe of its own");
    {
      std::lock_guard<std::mutex> l(stall_mutex_);
      stall_message_ = msg.str();
    }
    std::cerr << "\n[watchdog] " << msg.str() << "\n" << std::flush;
  }, !opts_.realtime);
}

void FlightLoop::beat(const char* where) {
  if (watchdog_) watchdog_->beat(where);
}

void FlightLoop::step_control(double t) {
  if (modes_.mode() == FlightMode::Pilot) return;  // yielded: the executive sends nothing, ever
  AttitudeCommand cmd = hover_command(t);
  // Down after the mission, it stays down: the detector only judges a descent.
  if (modes_.mode() == FlightMode::MissionOver && land_detector_.landed()) landed_after_mission_ = true;
  const bool landed = land_detector_.landed() || landed_after_mission_;
  // A flight controller is asked to arm only once the supervisor could fly it.
  if (fc_.reported && modes_.mode() == FlightMode::Standby && !sup_.armed()) {
    cmd.armed = false;
  } else if (modes_.mode() == FlightMode::Disarmed || (modes_.mode() == FlightMode::MissionOver && landed)) {
    cmd.armed = false;
  } else if (modes_.mode() == FlightMode::BlindDescent || start_blind_descent(t)) {
    cmd = blind_->step(t, ctrl_ticks_ * dt_, cfg_.supervisor.get_double("land_speed"));
    if (landed) cmd.armed = false;
  } else if (finite_state(state_)) {
    guarded(t, "control", [&] { cmd = p_.controller->step(state_, waypoint_, t); });
    // Landing: hold x/y with the controller, descend at a fixed rate (as the
    // DJI does), once over the landing spot.
    if (landing() && !approach_.relocating()) cmd.climb_rate = -cfg_.supervisor.get_double("land_speed");
    if (landed) cmd.armed = false;
  }
  if (!std::isfinite(cmd.roll) || !std::isfinite(cmd.pitch) || !std::isfinite(cmd.climb_rate) ||
      !std::isfinite(cmd.yaw_rate)) {
    cmd = hover_command(t);
    record_log(rec_, t, "error", "control", "non-finite command replaced by hover");
  }
  cmd.t = t;
  try {
    p_.hardware->command(cmd);
  } catch (const std::exception& e) {
    sup_.raise(t, Fault::HardwareError, std::string("command: ") + e.what());
    record_log(rec_, t, "error", "hardware", std::string("command: ") + e.what());
  }
  // Off its checked path the vehicle is where no plan was checked against the map.
  sup_.tracking(t, following_ && nominal(modes_.mode()) ? path_distance(state_.position, path_) : 0.0);
  // Off the ground only: on its gear the vehicle does not follow a tilt.
  const bool airborne =
      !landed && modes_.mode() != FlightMode::Disarmed && state_.position.z() - initial_.position.z() > 0.5;
  sup_.control(t, cmd, state_, airborne);
  if (opts_.realtime) {
    const auto now = Clock::now();
    if (t > 0) metrics_.control_period(std::chrono::duration<double>(now - last_ctrl_wall_).count(), ctrl_ticks_ * dt_);
    last_ctrl_wall_ = now;
    if (last_scan_wall_ >= 0) {
      metrics_.latency(since(wall0_) - last_scan_wall_);
      last_scan_wall_ = -1;
    }
  }
  if (rec_)
    rec_->write_record(kCommandRecord, t, {cmd.roll, cmd.pitch, cmd.climb_rate, cmd.yaw_rate, cmd.armed ? 1.0 : 0.0});
}

void FlightLoop::evaluate(double t) {
  const GroundTruthSource* gt = p_.hardware->ground_truth();
  if (!gt) return;
  const TruthState tr = gt->truth();
  metrics_.truth(tr, gt->clearance(), gt->collisions());
  metrics_.estimate(state_, tr);
  const bool tracked = following_ && path_.size() > 1;
  const double tracking_error = tracked ? metrics_.tracking(tr.pose.position, path_) : 0.0;
  if (rec_) {
    VehicleState s;
    s.orientation = tr.pose.orientation;
    const Quat& q = tr.pose.orientation;
    const Vec3 &p = tr.pose.position, &v = tr.velocity, &a = tr.acceleration;
    rec_->write_record(kTruthRecord, t,
                        {p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), s.yaw(), q.w(), q.x(), q.y(), q.z(), a.x(), a.y(),
                         a.z(), gt->clearance(), double(gt->collisions()),
                         tracked ? tracking_error : std::numeric_limits<double>::quiet_NaN()});
  }
}

void FlightLoop::progress(double t, bool final_line) {
  if (!opts_.progress) return;
  static const bool tty = ::isatty(2);
  if (!final_line && t - last_progress_ < (tty ? 0.5 : 10.0)) return;
  last_progress_ = t;
  const double wall = since(wall0_);
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << "t=" << t << "s  " << std::setw(12) << std::left << mission_.phase()
     << std::right << " mode=" << to_string(modes_.mode()) << "  pos=(" << state_.position.x() << ", " << state_.position.y()
     << ", " << state_.position.z() << ")  v=" << std::setprecision(2) << state_.velocity.norm() << " m/s  rtf="
     << std::setprecision(1) << (wall > 0 ? t / wall : 0.0) << "x";
  std::cerr << (tty ? "\r" : "") << os.str() << (tty ? "\033[K" : "\n") << (final_line && tty ? "\n" : "") << std::flush;
}

void FlightLoop::enter_realtime() {
  name_this_thread("kestrel-loop");
  // Memory first: no page fault in the loop (the heap and the stack it has,
  // and everything mapped later), then the stack it will use touched once.
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    std::cerr << "kestrel: warning: memory not locked (mlockall: " << std::strerror(errno)
              << "; needs CAP_IPC_LOCK or a higher RLIMIT_MEMLOCK): page faults may delay the loop\n";
  else if (locked_kib() == 0)
    std::cerr << "kestrel: warning: memory not locked (mlockall succeeded but the kernel counts no locked pages: "
                 "AddressSanitizer's runtime makes it a no-op): page faults may delay the loop\n";
  prefault_stack();
  sched_param sp{};
  sp.sched_priority = 50;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
    std::cerr << "kestrel: warning: no real-time priority for the control loop (needs CAP_SYS_NICE or root); "
                 "running at normal priority\n";
}

void FlightLoop::wait_for_flight_controller() {
  // What arrives before the flight clock starts is not the flight's.
  class Discard final : public SensorSink {
    void on_scan(ScanPtr) override {}
    void on_imu(const ImuSample&) override {}
  } discard;
  bool said = false;
  for (;;) {
    try {
      p_.hardware->advance(0.0, discard);
    } catch (const std::exception& e) {
      std::cerr << "kestrel: hardware plugin failed while waiting for its flight controller: " << e.what() << "\n";
      return;  // the loop's own hardware-error path takes it from here
    }
    const FlightControllerStatus s = p_.hardware->flight_controller();
    if (!s.reported || s.connected || !s.error.empty() || pending_stop_signal() != 0) return;
    if (!said) std::cerr << "kestrel: waiting for the flight controller (" << s.phase << ")\n";
    said = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

RunResult FlightLoop::run() {
  wait_for_flight_controller();  // before the clock starts: the supervisor's timeouts count from there
  wall0_ = Clock::now();
  last_ctrl_wall_ = wall0_;
  if (rec_) rec_->watch_thread(std::this_thread::get_id());  // its records should all be plain (flight_records.hpp)
  if (opts_.realtime) enter_realtime();
  const double max_time = opts_.max_time > 0 ? opts_.max_time : cfg_.mission.max_time;
  // After the mission ends (or fails) the loop runs on until disarmed, at most this much longer.
  constexpr double kWindDown = 60.0;
  bool timed_out = false;
  observe_start();  // operator console
  start_watchdog();
  long k = 0;
  double t = 0;
  for (;; ++k) {
    t = k * dt_;
    clock_->store(t, std::memory_order_relaxed);
    beat(LoopWatchdog::kLoop);
    if (opts_.realtime) std::this_thread::sleep_until(wall0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)));
    // Operator console: a simulated flight paced for a watching operator (the sleep changes nothing simulated).
    else if (opts_.pace > 0) std::this_thread::sleep_until(wall0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t / opts_.pace)));
    try {
      beat("hardware");
      p_.hardware->advance(t, *this);
      hardware_failing_since_ = -1;
    } catch (const std::exception& e) {
      // The vehicle is still up there: land it, on whatever the link still
      // carries, and end the flight only if the hardware stays dead.
      if (hardware_failing_since_ < 0) {
        hardware_failing_since_ = t;
        std::cerr << "\nkestrel: hardware plugin failed: " << e.what() << "\n";
        record_log(rec_, t, "error", "hardware", e.what());
      }
      sup_.raise(t, Fault::HardwareError, e.what());
      constexpr double kGiveUp = 10.0;  // s of a dead hardware link
      if (t - hardware_failing_since_ > kGiveUp) {
        const std::string why = "hardware plugin failing for " + std::to_string(kGiveUp) + " s: the flight ends";
        std::cerr << "kestrel: " << why << "\n";
        record_log(rec_, t, "error", "hardware", why);
        break;
      }
    }
    follow_flight_controller(t);
    handle_sensors(t);
    deliver_odometry(t);
    if (k % est_ticks_ == 0) {
      VehicleState s;
      guarded(t, "estimation", [&] { s = p_.estimation->state(t); });
      const bool ok = s.valid && finite_state(s);
      sup_.estimator(t, ok);
      if (ok) {
        state_ = s;
        sup_.arm(t);
        observe([&](FlightObserver& o) { o.on_state(t, s); });  // operator console
      }
      EstimatorHealth h;
      guarded(t, "estimation", [&] { h = p_.estimation->health(); });
      if (!h.ok) sup_.raise(t, Fault::EstimatorUnhealthy, h.reason);
      else sup_.clear(Fault::EstimatorUnhealthy);
      if (rec_) {
        const Vec3 &p = s.position, &v = s.velocity, &a = s.acceleration;
        rec_->write_record(kStateRecord, t, {p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), a.x(), a.y(), a.z(), s.yaw(),
                                              ok ? 1.0 : 0.0});
      }
    }
    deliver_plan(t);
    if (k % trk_ticks_ == 0) {
      step_mission(t);
      observe_tick(t);  // operator console
    }
    const bool plans = following_ && nominal(modes_.mode());  // a goto's plan is flown
    if (replan_now_ && plans && !pending_plan_ && !async_running_) {
      maybe_plan(t, replan_from_current_ || trajectory_.empty());
      replan_now_ = replan_from_current_ = false;
    }
    if (k % plan_ticks_ == 0 && plans) maybe_plan(t, trajectory_.empty());
    else if (k % plan_ticks_ == 0 && retrying_plan()) maybe_plan(t, true);
    if (k % ctrl_ticks_ == 0) {
      step_control(t);
      evaluate(t);
    }
    progress(t, false);
    const FlightMode mode = modes_.mode();
    const bool landed = land_detector_.landed() || landed_after_mission_;
    // A flight controller is left disarmed (or its link gone) before the executive ends.
    const bool fc_safe = !fc_.reported || !fc_.armed || !fc_.link_ok || (done_t_ >= 0 && t - done_t_ > 10.0);
    if (mode == FlightMode::Disarmed && (landed || t - done_t_ > 1.0) && fc_safe) break;
    // Done: on the ground after the land task, or with no land task to wait for.
    if (mode == FlightMode::MissionOver && !mission_.failed() && fc_safe &&
        (landed || mission_.results().empty() || mission_.results().back()["type"] != "land"))
      break;
    if (p_.hardware->finished()) break;
    if (flight_controller_ends(t)) break;
    if (t > max_time && !timed_out) {
      timed_out = true;
      sup_.request_land(t, "mission exceeded max_time " + std::to_string(max_time) + " s");
      done_t_ = t;
    }
    if (timed_out && t > max_time + kWindDown) break;
    if (done_t_ >= 0 && t - done_t_ > kWindDown) break;  // the mission's end (max_time's has its own)
  }
  watchdog_.reset();  // the workers' drain below may take long: not a stall
  if (async_running_) async_plan_.wait();
  odometry_worker_.drain();
  mapping_worker_.drain();
  planning_worker_.drain();
  finish_odometry_calls(t, true);
  for (auto& [slot, ctx] : p_.contexts) ctx->flush_deferred_logs();  // calls whose results were never taken
  observe([&](FlightObserver& o) { o.on_end(t); });  // operator console; waits for the MCAP log's queue
  // The recording's writer may run behind the flight (background_nice): the
  // time it takes to catch up counts in the wall time, as the MCAP log's does.
  if (rec_) rec_->flush();
  progress(t, true);

  RunResult r;
  const GroundTruthSource* gt = p_.hardware->ground_truth();
  const bool mission_ok = mission_.finished() && !mission_.failed() && !timed_out;
  const bool safe = !gt || gt->collisions() == 0;
  r.success = mission_ok && safe && sup_.events().empty() && fc_end_.empty() && goal_missed_.empty();
  if (!safe) r.failure = "collision";  // first: with the sim's crash_on_collision it also ended the flight
  else if (!fc_end_.empty()) r.failure = fc_end_;
  else if (mission_ok && sup_.events().empty() && !goal_missed_.empty()) r.failure = goal_missed_;
  else if (!mission_ok) r.failure = timed_out ? "mission exceeded max_time" : mission_.failure().empty() ? "mission did not finish: " + mission_.phase() : mission_.failure();
  else if (!sup_.events().empty()) r.failure = "failsafe triggered: " + sup_.events().front().cause;

  Json& s = r.summary;
  s["success"] = r.success;
  s["failure"] = r.failure;
  s["mission"] = cfg_.mission.name;
  s["config"] = cfg_.file;
  s["seed"] = opts_.seed ? *opts_.seed : cfg_.seed;
  s["mission_time_s"] = mission_ok ? t : t;
  s["collisions"] = gt ? gt->collisions() : 0;
  s["min_clearance_m"] = gt ? Json(metrics_.min_clearance()) : Json(nullptr);
  s["goal_error_m"] = std::isnan(goal_error_) ? Json(nullptr) : Json(goal_error_);
  s["max_tracking_error_m"] = metrics_.max_tracking_error();
  // How close the estimate came to the response checks' limits (supervisor.hpp).
  s["estimate_response_mps"] = {{"commands_max", sup_.max_command_response()}, {"imu_max", sup_.max_imu_response()}, {"imu_drift_max", sup_.max_imu_drift()}};
  s["sensor_rates_hz"] = {{"scan", {{"configured", scan_rate_.configured()}, {"measured", scan_rate_.measured()}}},
                          {"imu", {{"configured", imu_rate_.configured()}, {"measured", imu_rate_.measured()}}}};
  s["replans"] = metrics_.replans();
  Json m = metrics_.summary();
  for (auto it = m.begin(); it != m.end(); ++it) s[it.key()] = it.value();
  s["odometry_rejected"] = odom_rejected_;
  s["plugin_errors"] = plugin_errors_;
  s["guard_stops"] = guard_stops_;
  s["guard_replans"] = guard_replans_;
  s["map_phantoms"] = map_truth_.summary();
  s["tasks"] = mission_.results();
  Json ev = Json::array();
  for (const SafetyEvent& e : sup_.events())
    ev.push_back({{"t", e.t}, {"from", to_string(e.from)}, {"to", to_string(e.to)}, {"cause", e.cause}});
  s["failsafes"] = ev;
  Json fm = Json::array();
  for (const FlightModeChange& c : modes_.changes())
    fm.push_back({{"t", c.t}, {"from", to_string(c.from)}, {"event", to_string(c.event)}, {"to", to_string(c.to)}});
  s["flight_modes"] = fm;
  s["flight_mode"] = to_string(modes_.mode());  // the mode the flight ended in
  if (stop_requested_) {
    s["stopped_by_signal"] = pending_stop_signal() == SIGINT ? "SIGINT" : "SIGTERM";
    s["stop_signals"] = stop_signal_count();
  }
  if (fc_.reported)
    s["flight_controller"] = {{"phase", fc_.phase}, {"mode", fc_.mode}, {"armed", fc_.armed},
                              {"was_in_control", fc_was_in_control_}, {"battery_voltage", fc_.battery_voltage},
                              {"clock_offset_s", fc_.clock_offset}, {"ended_by", fc_end_}};
  Json pl = Json::object(), mods = Json::object();
  for (const auto& slot : slot_names()) {
    pl[slot] = cfg_.slots.at(slot).plugin;
    try {
      mods[slot] = p_.by_slot.at(slot)->report();
    } catch (const std::exception& e) {
      mods[slot] = {{"error", e.what()}};
    }
  }
  s["pipeline"] = pl;
  s["modules"] = mods;
  s["realtime"] = opts_.realtime;
  // Records the loop's thread made as JSON itself (not queued plain): 0 is the contract.
  s["loop_json_records"] = rec_ ? rec_->json_records_on_watched_thread() : 0;
  Json waited = Json::object();
  for (const char* slot : {"odometry", "mapping", "planning"}) waited[slot] = waited_[slot];
  s["loop_waited_s"] = waited;  // wall time the loop spent waiting for each slot's worker
  s["wall_time_s"] = since(wall0_);
  s["real_time_factor"] = s["wall_time_s"].get<double>() > 0 ? t / s["wall_time_s"].get<double>() : 0.0;
  return r;
}

}  // namespace kestrel
