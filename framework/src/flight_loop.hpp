#pragma once
// One flight: the executive's tick loop over a built pipeline.
#include "blind_descent.hpp"
#include "flight_records.hpp"
#include "flight_mode.hpp"
#include "sensor_rates.hpp"
#include <atomic>
#include <deque>
#include <future>
#include <limits>
#include <optional>
#include <stdexcept>

#include "flight_metrics.hpp"
#include "kestrel/loader.hpp"
#include "landing_spot.hpp"
#include "loop_watchdog.hpp"
#include "map_truth.hpp"
#include "kestrel/isolated_returns.hpp"
#include "kestrel/recorder.hpp"
#include "kestrel/supervisor.hpp"
#include "land_detector.hpp"
#include "mission_runner.hpp"
#include "pipeline.hpp"
#include "slot_worker.hpp"

namespace kestrel {

class FlightLoop : public SensorSink {
 public:
  FlightLoop(const PipelineConfig& cfg, const RunOptions& opts, Pipeline& p, Recorder* rec, std::atomic<double>* clock);
  RunResult run();

  void on_scan(ScanPtr scan) override { scans_.push_back(std::move(scan)); }
  void on_imu(const ImuSample& imu) override { imus_.push_back(imu); }
  /// Handed to odometry at once, on this thread: it may start on the sweep
  /// while its worker still registers the previous one.
  void on_scan_progress(const ScanProgress& p) override;

 private:
  // A call handed to a slot's worker: what it returned and how long it took.
  template <class R>
  struct Call {
    double t = 0;              ///< when it was made
    std::future<void> done;    ///< ready when it has run; rethrows its throw
    std::shared_ptr<R> out = std::make_shared<R>();
    std::shared_ptr<double> took = std::make_shared<double>(0.0);  ///< s of compute
  };
  struct PendingOdometry {
    Call<std::optional<OdometryEstimate>> call;
    ScanPtr scan;
    double received_wall;
  };
  struct PendingPlan {
    double due;
    PlanRequest request;
    PlanResult result;
    bool splice;
    uint64_t generation = 0;  ///< plans of an older generation were overtaken by the guard: dropped
    // Fixed charge: the plan runs on the planning worker until it is due.
    std::shared_ptr<std::future<void>> done;
    std::shared_ptr<PlanResult> out;
  };

  void handle_sensors(double t);
  /// A config that does not match what the vehicle does: a warning on the terminal, in the log, to the console.
  void warn_config(double t, const std::string& msg);
  void deliver_odometry(double t);
  void step_mission(double t);  ///< 10 Hz: the supervisor, the flight mode, the mission (flight_loop_modes.cpp)
  void maybe_plan(double t, bool from_current_state);
  /// The planning slot's clearance (its d_min by the slot's convention).
  double planner_clearance() const;
  /// A goal the planner would refuse is moved within the goto's relax (flight_goal.cpp).
  void move_refused_goal(double t, const Box& bounds);
  /// A goal move, on the terminal, in the log and to the console.
  void say_goal(double t, const std::string& msg);
  void deliver_plan(double t);
  bool retrying_plan() const;
  void guard_trajectory(double t);  // flight_guard.cpp
  void stop_following(double t);    ///< drops the plan being flown (hold, land, end of the goto)
  // The flight modes (flight_mode.hpp), in flight_loop_modes.cpp.
  /// Applies `e` to the mode: a change is logged and recorded ("mode"); a refused event changes nothing.
  void fire(double t, FlightEvent e, const std::string& cause);
  /// The supervisor's new events: logged and recorded ("failsafe"), and fired as flight events.
  void follow_supervisor(double t);
  /// A vehicle's hardware: advance(0) until its flight controller is heard from (or fails).
  void wait_for_flight_controller();
  /// --realtime: locked memory, a pre-faulted stack, SCHED_FIFO for this thread.
  void enter_realtime();
  /// After each advance(): the flight controller's status (a vehicle's
  /// hardware): its link, a pilot's takeover, the battery (flight_loop_fc.cpp).
  void follow_flight_controller(double t);
  /// The flight controller ended the flight: its hand-over failed, or the pilot has the vehicle and disarmed.
  bool flight_controller_ends(double t) const;
  /// The estimate has come loose or stopped (estimate_unresponsive, estimator_stale): the blind
  /// descent starts (its braking from the velocity the commands say the vehicle has). Whether it flies.
  bool start_blind_descent(double t);
  /// Out of the mission into a failsafe: the plan is dropped, the hold (or the landing) is where the vehicle is.
  void enter_failsafe(double t);
  /// The failsafe's waypoint (hold, or the landing over a clear spot) and its operator commands.
  void step_failsafe(double t, bool was_nominal);
  /// The mission's intent turned into waypoints and plans, its changes into flight events.
  void step_intent(double t);
  /// The goals the mission reached since the last call, judged by the truth (goal_error_).
  void judge_goals();
  /// A descent is commanded: the mission's land task, or the supervisor's landing.
  bool landing() const { return intent_.kind == MissionIntent::Land || failsafe_landing(modes_.mode()); }
  /// The landing's waypoint (landing_spot.hpp), its choice of spot logged.
  Vec3 landing_waypoint(double t);
  void start_watchdog();
  /// Tells the watchdog the loop is alive and about to call `where` (a string with static storage).
  void beat(const char* where);
  void step_control(double t);
  void evaluate(double t);
  void progress(double t, bool final_line);
  // Operator console (issue 9), in flight_operator.cpp.
  template <class F>
  void observe(F&& f) {
    for (FlightObserver* o : opts_.observers) f(*o);
  }
  void observe_start();
  void observe_tick(double t);
  void apply_operator(double t);
  double charge(double fixed, double measured) const;
  template <class R, class F>
  Call<R> post(SlotWorker& w, double t, F&& f);
  template <class R>
  bool arrived(Call<R>& c, const std::string& slot, double t);
  void finish_odometry_calls(double t, bool wait);
  template <class F>
  bool guarded(double t, const std::string& slot, F&& f);

  const PipelineConfig& cfg_;
  const RunOptions& opts_;
  Pipeline& p_;
  Recorder* rec_;
  std::atomic<double>* clock_;  // read by the plugins' own threads
  Supervisor sup_;
  MissionRunner mission_;
  FlightMetrics metrics_;

  double dt_;
  long est_ticks_, trk_ticks_, plan_ticks_, ctrl_ticks_;
  bool measured_;
  Pose initial_;
  Iso3 T_map_odom_, T_base_lidar_;

  std::vector<ScanPtr> scans_;
  std::vector<ImuSample> imus_;
  std::deque<PendingOdometry> pending_odom_;
  std::deque<Call<ObstacleMapPtr>> pending_maps_;
  SlotWorker odometry_worker_, mapping_worker_, planning_worker_;
  std::deque<std::future<void>> odometry_imu_calls_;  ///< IMU samples handed to odometry, oldest first
  std::map<std::string, double> waited_;  ///< slot -> wall seconds the loop waited for its results
  std::optional<PendingPlan> pending_plan_;
  std::future<PendingPlan> async_plan_;
  bool async_running_ = false;

  ObstacleMapPtr map_;
  VehicleState state_;
  Waypoint waypoint_;
  TrackingOutput track_;
  MissionIntent intent_;
  Trajectory trajectory_;
  bool following_ = false;
  double plan_yaw_ = 0;
  Vec3 goal_ = Vec3::Zero();
  /// The goto (index, goal) whose goal move_refused_goal() could not move, logged once.
  std::optional<std::pair<size_t, Vec3>> unrelaxable_;
  std::string goal_missed_;  ///< judge_goals(): the first goal the truth missed beyond mission.goal_miss_*
  std::vector<Vec3> path_;
  FlightModeMachine modes_;  ///< the flight mode (flight_mode.hpp): its changes come from fire() alone
  Vec3 hold_p_ = Vec3::Zero();
  double hold_yaw_ = 0;
  LandDetector land_detector_;  ///< landed(): on the ground, as of the last mission step
  /// m around the landing's column where its ground is looked for, and how
  /// far the vehicle may drift from where it saw it.
  static constexpr double kGroundRadius = 2.0;
  LandingGround landing_ground_{kGroundRadius};  ///< the floor this descent had mapped under it (landing_spot.hpp)
  SensorRateCheck scan_rate_{"scan", 10.0}, imu_rate_{"imu", 50.0};  ///< rates.scan / rates.imu against the stamps delivered
  double brake_acceleration_ = 1.0;   ///< supervisor.brake_acceleration (the guard's stop)
  double imu_timeout_ = 0.2;          ///< supervisor.imu_timeout: IMU samples stamped further ahead are refused
  long imu_ahead_ = 0;                ///< IMU samples refused as stamped ahead of the loop's clock
  bool stop_requested_ = false;        ///< a SIGINT / SIGTERM has been turned into a landing
  int stop_signals_seen_ = 0;          ///< signals the loop has answered (a second one is logged and ignored)
  FlightControllerStatus fc_;          ///< the hardware's flight controller, as of the last advance()
  bool landed_after_mission_ = false;  ///< the mission ended on the ground (waiting there for the flight controller to disarm)
  bool fc_was_in_control_ = false;     ///< the executive has flown the vehicle (the hand-over succeeded once)
  bool fc_battery_land_ = false;       ///< the low battery's landing has been asked for
  std::string fc_end_;                 ///< why the flight controller ended the flight ("" while it has not)
  std::optional<FlightControllerStatus> fc_logged_;  ///< the last status written to the recording (written on change)
  double hardware_failing_since_ = -1;  ///< first time of the current run of hardware errors (-1: none)
  double mixed_pixel_angle_ = 0.0;     ///< rad, scan_filter.mixed_pixel_angle
  IsolatedReturnFilter isolated_;      ///< scan_filter.isolated_*
  std::optional<BlindDescent> blind_;  ///< the blind descent's braking, from its start (FlightMode::BlindDescent)
  /// The largest true distance from a goal at the moment the estimate
  /// reached it (NaN: none reached, or no truth): success is judged by the
  /// estimate, and an estimate that drifted "reaches" a goal metres away.
  double goal_error_ = std::numeric_limits<double>::quiet_NaN();
  size_t results_judged_ = 0;  ///< mission results already judged against the truth
  double done_t_ = -1;  ///< when the mission ended or max_time ran out (-1: neither): the wind-down counts from it
  int odom_rejected_ = 0;
  int plugin_errors_ = 0;
  int guard_stops_ = 0, guard_replans_ = 0;
  bool replan_now_ = false;      ///< a plan at once, not at the next 1 Hz tick (guard, tracker case 2)
  bool replan_from_current_ = false;  ///< ... and from the current state (tracker case 2)
  bool last_request_from_current_ = false;  ///< the plan under way (if any) starts from the current state
  bool guard_replanning_ = false;  ///< that plan is on its way
  bool braking_ = false;           ///< the guard's stop is being flown until a plan arrives
  uint64_t plan_generation_ = 0;
  std::map<std::string, std::pair<double, std::string>> last_throw_;  ///< slot -> (time, message)
  double last_scan_wall_ = -1;
  std::optional<Vec3> last_odom_p_;
  double last_odom_t_ = 0;  ///< time stamp of last_odom_p_
  double last_progress_ = -1e9;
  double last_map_record_ = -1e9;
  MapTruthMetric map_truth_;  // the map's phantom voxels, against the simulator's geometry
  Iso3 T_world_map_ = Iso3::Identity();  // the odometry's frame in the truth's, at the newest odometry
  std::unique_ptr<LoopWatchdog> watchdog_;  // while run() steps
  std::mutex stall_mutex_;
  std::string stall_message_;  // the watchdog's, for the supervisor once the loop is back
  LandingApproach approach_;  // the landing's spot and phase (supervisor.landing_*)
  bool observed_path_empty_ = true;  ///< operator console: the observers last saw no plan
  std::chrono::steady_clock::time_point wall0_, last_ctrl_wall_;
};

template <class R, class F>
FlightLoop::Call<R> FlightLoop::post(SlotWorker& w, double t, F&& f) {
  Call<R> c;
  c.t = t;
  c.done = w.post(t, [out = c.out, took = c.took, f = std::forward<F>(f)]() mutable {
    const auto w0 = std::chrono::steady_clock::now();
    f(*out);
    *took = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  });
  return c;
}

// Whether a call's result is due at t: after the slot's fixed latency, or
// (charge: measured) after the compute time it took. On the vehicle a call
// that has not finished is simply not due yet; in simulation the loop waits.
template <class R>
bool FlightLoop::arrived(Call<R>& c, const std::string& slot, double t) {
  if (!measured_ && c.t + cfg_.slots.at(slot).latency > t + 1e-9) return false;
  const bool ready = c.done.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  if (!ready && opts_.realtime) return false;
  if (!ready) {  // the loop waits: the slot's compute is what limits the real-time factor
    const auto w0 = std::chrono::steady_clock::now();
    c.done.wait();
    waited_[slot] += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
  return !measured_ || c.t + *c.took <= t + 1e-9;
}

/// The slot's name with static storage (slot_names()), for the watchdog to read while the call runs.
inline const char* slot_literal(const std::string& slot) {
  for (const std::string& s : slot_names())
    if (s == slot) return s.c_str();
  return "plugin";
}

// A plugin call that may throw: the error is counted, logged and (unless it
// rejected bad input) raised as a fault; the flight goes on.
template <class F>
bool FlightLoop::guarded(double t, const std::string& slot, F&& f) {
  try {
    beat(slot_literal(slot));
    f();
    beat("loop");
    return true;
  } catch (const std::exception& e) {
    beat("loop");
    ++plugin_errors_;
    const std::string msg = slot + " plugin '" + cfg_.slots.at(slot).plugin + "' threw: " + e.what();
    record_log(rec_, t, "error", slot, msg);
    observe([&](FlightObserver& o) { o.on_event(t, LogLevel::Error, slot, msg); });  // operator console
    // Input rejected at a boundary is not a plugin fault; anything else is.
    if (!dynamic_cast<const std::invalid_argument*>(&e)) last_throw_[slot] = {t, msg};
    return false;
  }
}

}  // namespace kestrel
