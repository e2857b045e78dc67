// Schemas of the framework's own config sections. They use the same machinery
// as plugin schemas, so typos get the same errors and docs are generated alike.
#include <limits>

#include "kestrel/config.hpp"

namespace kestrel {

const std::vector<std::string>& top_level_keys() {
  static const std::vector<std::string> k = {"include", "name", "description", "seed", "world", "plugin_paths",
                                             "rates", "hardware", "lidar", "odometry", "mapping", "estimation", "planning",
                                             "tracking", "control", "mission", "supervisor", "recorder", "timing",
                                             "scan_filter", "faults"};
  return k;
}

const ParamSchema& rates_schema() {
  static const ParamSchema s = ParamSchema()
      .add_double("scan", 10, "Hz", 1, 40, "LiDAR sweep rate (must match the hardware's)")
      .add_double("imu", 50, "Hz", 10, 1000, "IMU rate (must match the hardware's)")
      .add_double("estimator", 50, "Hz", 10, 400, "estimator output rate")
      .add_double("planner", 1, "Hz", 0.1, 20, "replanning rate (paper: 1 Hz)")
      .add_double("tracker", 10, "Hz", 1, 100, "waypoint publishing rate (paper: 10 Hz)")
      .add_double("controller", 50, "Hz", 10, 400, "control rate (paper: 50 Hz)");
  return s;
}

const ParamSchema& supervisor_schema() {
  static const ParamSchema s = ParamSchema()
      .add_double("startup_grace", 5.0, "s", 0, 120,
                  "watchdogs arm this long after start, or as soon as the state is valid; the mission waits for a valid state")
      .add_double("imu_timeout", 0.2, "s", 0.01, 10,
                  "IMU older than this trips the IMU watchdog; a sample stamped further ahead of the loop's clock "
                  "(a clock jump) counts as none")
      .add_double("odometry_timeout", 0.6, "s", 0.05, 10, "odometry older than this trips the odometry watchdog")
      .add_double("odometry_jump", 0.5, "m", 0.05, 100,
                  "an odometry pose farther than this from the last accepted one, beyond what the vehicle can have "
                  "flown in between (estimated speed + 1 m/s), is a jump: rejected, and the vehicle holds")
      .add_double("degenerate_timeout", 60.0, "s", 0, 600,
                  "odometry that reports degenerate geometry (a direction its scans leave unconstrained, so the pose "
                  "may drift along it) this long without a break trips a fault: hold, then land. Shorter spells are "
                  "flown on: an estimate that sticks meanwhile is caught by the command-response check "
                  "(estimate_unresponsive) within seconds; this bound is for a slow drift no command shows, as in a "
                  "hover (docs/faults.md; 0 disables)")
      .add_double("degenerate_sd", 0.0, "m", 0, 10,
                  "a degenerate sweep whose reported position sd along its weakest direction is within this still "
                  "localizes the vehicle (a tunnel's pilasters, cabinets and portals along its axis), and its time "
                  "does not count towards degenerate_timeout; the spell still ends only on a sweep that is not "
                  "degenerate. For an odometry whose covariance is calibrated (mars: NEES on simulated pairs); "
                  "0: every degenerate sweep counts")
      .add_double("command_response_window", 4.0, "s", 0, 60,
                  "window over which the estimated velocity must follow the commanded tilt (g tan(tilt) "
                  "integrated); an estimate that does not has come loose from the vehicle, as a LiDAR "
                  "odometry held still in a featureless tunnel: land (0 disables)")
      .add_double("command_response_limit", 2.0, "m/s", 0.1, 100,
                  "largest difference over command_response_window between the commanded and the estimated "
                  "change of horizontal velocity (drag, wind and the attitude's lag stay well under it)")
      .add_double("imu_response_window", 2.0, "s", 0.5, 60,
                  "window over which the estimated velocity must follow the IMU's measured acceleration "
                  "(imu_response_limit)")
      .add_double("imu_response_limit", 1.0, "m/s", 0, 100,
                  "largest difference over imu_response_window between the velocity change the IMU measured "
                  "(its specific force in the map by the estimate's attitude) and the estimated one; catches what "
                  "no command shows, as a vehicle coasting on while its odometry holds a pose: land "
                  "(estimate_unresponsive). A 1 degree tilt error of the estimate reads as 0.34 m/s over 2 s "
                  "(docs/faults.md; 0 disables)")
      .add_double("imu_drift_span", 8.0, "s", 0, 120,
                  "span of consecutive imu_response_window windows whose sum is judged too (imu_drift_limit): a "
                  "slow slip of the estimate stays under the window's limit in every window (0 disables)")
      .add_double("imu_drift_limit", 1.5, "m/s", 0.1, 100,
                  "largest difference over imu_drift_span between the velocity change the IMU measured and the "
                  "estimated one, each window judged by the IMU biases learnt before the span began: an estimate "
                  "that slides a few tenths of a m/s^2 behind the vehicle (docs/faults.md)")
      .add_double("estimator_timeout", 0.2, "s", 0.01, 10, "estimator state older than this trips its watchdog")
      .add_int("planner_failures", 3, "", 1, 100, "consecutive failed plans before holding position")
      .add_double("hold_timeout", 3.0, "s", 0, 600, "a cause that persists this long in hold escalates to land")
      .add_double("land_timeout", 30.0, "s", 1, 600,
                  "a landing longer than this is logged; what follows is land_timeout_action")
      .add_enum("land_timeout_action", "descend", {"descend", "terminate"},
                "after land_timeout: descend on until the touchdown is detected or the open-loop descent at "
                "land_speed has covered the height the landing started from (never disarm in the air), or "
                "terminate (cut the motors wherever the vehicle is: only where a fall is safer than a flyaway)")
      .add_double("land_speed", 0.5, "m/s", 0.1, 2, "descent speed when landing")
      .add_double("watchdog_timeout", 5.0, "s", 0, 600,
                  "wall time without a step of the flight loop (a slot call that hangs) after which its watchdog "
                  "thread hands the vehicle to the hardware's own failsafe (hover, then land); on a vehicle "
                  "(--realtime) a few control periods, e.g. 0.5 (0: no watchdog)")
      .add_double("watchdog_timeout_simulated", 30.0, "s", 0, 600,
                  "the same on a simulated clock (no --realtime), at least 20 times the slowest of the last 256 "
                  "steps: a simulated vehicle does not move while the loop waits, and a loaded machine's waits "
                  "(5 s seen beside builds) are no hang (0: no watchdog)")
      .add_double("landing_search_radius", 5.0, "m", 0, 50,
                  "a landing whose column holds a mapped obstacle (a roof, rubble) first moves at its altitude "
                  "to the nearest clear column within this distance (landing_spot.hpp; 0: straight down)")
      .add_double("landing_relocate_timeout", 20.0, "s", 0, 600,
                  "a landing not over its clear column after this long comes down where the vehicle is: one "
                  "that cannot get there (wind, a closed way) must not hover until its battery is gone (0: no limit)")
      .add_double("landing_clearance", 0.5, "m", 0.1, 5,
                  "the landing column and the way to it keep this far from every mapped obstacle")
      .add_vector("geofence_min", {-1e4, -1e4, -1}, "m", 3, std::nullopt, std::nullopt, "geofence lower corner (map); its floor (z) is not judged while the vehicle lands, so that a "
                  "height estimate that drifted down does not stop a landing above the ground")
      .add_vector("geofence_max", {1e4, 1e4, 100}, "m", 3, std::nullopt, std::nullopt, "geofence upper corner (map)")
      .add_double("geofence_margin", 0.5, "m", 0, 10,
                  "planned trajectories keep this far inside the geofence, so that a tracking error along the fence "
                  "(a flight ceiling, say) does not breach it")
      .add_double("max_altitude", 30, "m", 0.5, 500, "altitude above the start limit")
      .add_double("min_plan_altitude", 0.5, "m", -100, 100,
                  "planned trajectories stay this high above the start (the take-off point): the LiDAR never "
                  "sees below the ground, and unseen space is planned through as free")
      .add_double("max_tracking_error", 1.0, "m", 0.1, 10,
                  "an estimate farther than this from the planned path it follows is a fault: hold, then the "
                  "mission replans from the hover")
      // The trajectory guard (flight_guard.cpp): each new map against the trajectory ahead.
      .add_double("guard_clearance", 0.75, "m", 0, 10,
                  "a trajectory ahead that comes closer than this to an obstacle centre of the newest map is blocked "
                  "(keep it below the planner's d_min; 0 disables the guard)")
      .add_double("guard_horizon", 3.0, "s", 0.1, 60, "how far ahead of the current waypoint the guard looks")
      .add_double("brake_acceleration", 1.0, "m/s^2", 0.1, 20,
                  "deceleration of the guard's stop, when a blocked trajectory cannot wait for a new plan (no more "
                  "than the controller's acceleration limit)");
  return s;
}

const ParamSchema& recorder_schema() {
  static const ParamSchema s = ParamSchema()
      .add_bool("enabled", true, "write the flight recording to --out")
      .add_int("scan_decimation", 5, "", 0, 1000, "record every n-th LiDAR scan (1 = all, 0 = none)")
      .add_double("flush_period", 0.5, "s", 0.05, 1.0, "wall time between flushes to disk (bounds data lost on a crash)")
      // The MCAP flight log (issue 9), written by the kestrel tool next to the recording.
      .add_bool("mcap", true, "also write flight.mcap (Foxglove / Lichtblick channels, see docs/operator-console.md)")
      .add_enum("mcap_compression", "zstd", {"zstd", "lz4", "none"}, "compression of the MCAP chunks")
      .add_int("mcap_chunk_kb", 1024, "KiB", 4, 65536,
               "uncompressed size of an MCAP chunk; a crash loses at most the chunk being written");
  return s;
}

const ParamSchema& timing_schema() {
  static const ParamSchema s = ParamSchema()
      .add_enum("charge", "fixed", {"fixed", "measured"},
                "compute time charged to simulated time: each slot's fixed latency (bit-exact) or measured wall time")
      .add_double("step", 0.005, "s", 0.001, 0.02, "executive tick; every rate's period must be a multiple of it");
  return s;
}

const ParamSchema& scan_filter_schema() {
  static const ParamSchema s = ParamSchema().add_double(
      "mixed_pixel_angle", 0.0, "deg", 0, 45,
      "the map leaves out a sweep's mixed pixels: returns whose segments to both azimuth neighbours run within "
      "this angle of their beam, as a depth edge's straddled footprint gives (mixed_pixels.hpp; 0: keep all)")
      .add_int("isolated_neighbours", 0, "", 0, 24,
               "the map leaves out returns with fewer neighbours than this within the radius below, as smoke, "
               "dust and snow give (Dynamic Radius Outlier Removal, isolated_returns.hpp; 0: keep all, DROR: 3)")
      .add_double("isolated_radius_factor", 3.0, "", 0.5, 20,
                  "the neighbours' radius, in the sweep's azimuth steps at the point's range (DROR's beta)")
      .add_double("isolated_min_radius", 0.05, "m", 0.0, 1.0, "the neighbours' radius at least (DROR's r_min)");
  return s;
}

const ParamSchema& mission_schema() {
  static const ParamSchema s = ParamSchema()
      .add_string("name", "", "mission name for reports")
      .add_double("max_time", 600, "s", 1, 1e5, "the mission fails when it takes longer")
      .add_double("goal_miss_fraction", 0.02, "", 0, 1,
                  "where the hardware knows the truth (the simulator): a goal the estimate reached, but the vehicle "
                  "missed by more than this fraction of the distance it had flown (at least goal_miss_floor), fails "
                  "the run: success is judged by the estimate, and a drifted one reaches goals metres away "
                  "(docs/campaigns.md; 0: not judged)")
      .add_double("goal_miss_floor", 1.0, "m", 0, 1e3, "the least miss goal_miss_fraction allows");
  return s;
}

const std::vector<std::string>& task_types() {
  static const std::vector<std::string> t = {"takeoff", "goto", "hover", "rotate", "land"};
  return t;
}

const ParamSchema* task_schema(const std::string& type) {
  static const ParamSchema takeoff = ParamSchema()
      .add_double("altitude", 1.5, "m", 0.3, 50, "height above the start position")
      .add_double("tolerance", 0.15, "m", 0.01, 2, "reached when this close")
      .add_double("timeout", 30, "s", 1, 1e4, "task fails after this");
  static const ParamSchema go = ParamSchema()
      .add_vector("position", {0, 0, 0}, "m", 3, std::nullopt, std::nullopt, "target position in map").required()
      .add_double("yaw", std::numeric_limits<double>::quiet_NaN(), "rad", -7, 7, "target yaw; unset keeps the current heading")
      .add_double("tolerance", 0.25, "m", 0.01, 5, "reached when this close and slow")
      .add_double("timeout", 120, "s", 1, 1e4, "task fails after this")
      .add_bool("direct", false, "send the target straight to the controller, no planner (the paper's control test)")
      .add_double("relax", 0.5, "m", 0, 5,
                  "a goal the planner would refuse (closer than its d_min to the map's obstacles, or outside the "
                  "planning bounds: a goal beside a wall, or one a drifted map has moved into the floor) is moved to "
                  "the nearest point this close that is not (at most d_min less a voxel's half-diagonal away, so "
                  "never through a mapped surface), and reached there; the task's result names the move "
                  "(docs/architecture.md, The mission; 0: never moved, the planner refuses it)")
      .add_double("settle", 0.5, "s", 0, 60, "must stay within tolerance this long to count as reached");
  static const ParamSchema hover = ParamSchema()
      .add_double("duration", 5, "s", 0, 1e4, "hold the current target this long");
  static const ParamSchema rotate = ParamSchema()
      .add_double("angle", 6.283185307179586, "rad", -62.9, 62.9, "yaw to turn in place (2 pi = one overview turn)")
      .add_double("rate", 0.5, "rad/s", 0.05, 3, "yaw rate of the turn")
      .add_double("timeout", 60, "s", 1, 1e4, "task fails after this");
  static const ParamSchema land = ParamSchema()
      .add_double("timeout", 30, "s", 1, 1e4, "task fails after this");
  if (type == "takeoff") return &takeoff;
  if (type == "goto") return &go;
  if (type == "hover") return &hover;
  if (type == "rotate") return &rotate;
  if (type == "land") return &land;
  return nullptr;
}

const std::vector<std::string>& fault_types() {
  static const std::vector<std::string> t = {"lidar_dropout", "imu_nan", "odometry_jump", "planner_fail",
                                             "planner_overrun", "plugin_throw", "plugin_hang", "estimator_stale",
                                             "clock_jump", "odometry_stuck", "odometry_slip"};
  return t;
}

const ParamSchema* fault_schema(const std::string& type) {
  static const ParamSchema lidar = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the LiDAR stops delivering sweeps").required()
      .add_double("duration", 2.0, "s", 0, 1e5, "how long no sweep arrives");
  static const ParamSchema imu = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the IMU starts sending NaN").required()
      .add_double("duration", 0.5, "s", 0, 1e5, "how long every IMU sample is NaN");
  static const ParamSchema jump = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the odometry diverges").required()
      .add_vector("offset", {2.0, 0.0, 0.0}, "m", 3, -1e3, 1e3,
                  "added to every odometry position from then on (a divergence, not a blip)");
  static const ParamSchema stuck = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the odometry sticks").required()
      .add_double("duration", 10.0, "s", 0, 1e5,
                  "how long every odometry pose is the one of `at` (not flagged degenerate: the odometry "
                  "believes it, as a LiDAR odometry held by a featureless tunnel does)");
  static const ParamSchema slip = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the odometry starts to slip").required()
      .add_double("duration", 12.0, "s", 0, 1e5, "how long it slips (then it gives its own poses again: a jump)")
      .add_double("deceleration", 0.3, "m/s^2", 0.01, 10,
                  "how fast the poses fall behind, along the horizontal direction of travel (not flagged "
                  "degenerate: a scan matcher a tunnel's walls hold back a little more with every sweep)");
  static const ParamSchema planner = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time of the first affected plan").required()
      .add_double("duration", 5.0, "s", 0, 1e5, "plans requested in this window are affected");
  static const ParamSchema stale = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the estimator stops giving a valid state").required()
      .add_double("duration", 5.0, "s", 0, 1e5, "how long every state is invalid");
  static const ParamSchema thrower = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the plugin starts throwing").required()
      .add_double("duration", 1.0, "s", 0, 1e5, "every step call in this window throws")
      .add_enum("slot", "mapping", {"hardware", "odometry", "mapping", "estimation", "planning", "tracking", "control"},
                "the slot whose plugin throws");
  if (type == "lidar_dropout") return &lidar;
  if (type == "imu_nan") return &imu;
  if (type == "odometry_jump") return &jump;
  if (type == "odometry_stuck") return &stuck;
  if (type == "odometry_slip") return &slip;
  if (type == "planner_fail" || type == "planner_overrun") return &planner;
  static const ParamSchema hanger = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time of the call that hangs").required()
      .add_double("hang", 8.0, "s", 0.01, 3600, "wall-clock time the call does not return")
      .add_enum("slot", "control", {"hardware", "odometry", "mapping", "estimation", "planning", "tracking", "control"},
                "the slot whose plugin hangs");
  if (type == "plugin_throw") return &thrower;
  if (type == "plugin_hang") return &hanger;
  if (type == "estimator_stale") return &stale;
  static const ParamSchema clock = ParamSchema()
      .add_double("at", 0, "s", 0, 1e5, "simulated time the flight controller's clock steps").required()
      .add_double("offset", 2.0, "s", -1e3, 1e3,
                  "added to the stamp of every IMU sample from then on (negative: back in time)");
  if (type == "clock_jump") return &clock;
  return nullptr;
}

}  // namespace kestrel
