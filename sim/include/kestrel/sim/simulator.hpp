#pragma once
// The simulated MAV: dynamics (or a scripted kinematic motion), LiDAR, IMU and
// optional GNSS over one world, with ground truth for evaluation. Seeded and
// deterministic: the same world, config, seed and command sequence give the
// same output bit for bit. Each sensor draws from its own random stream, so
// enabling one sensor does not change another's noise.
#include <cmath>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "kestrel/ground_truth.hpp"
#include "kestrel/sim/dynamics.hpp"
#include "kestrel/sim/imu.hpp"
#include "kestrel/sim/lidar.hpp"
#include "kestrel/sim/rigid_body_config.hpp"
#include "kestrel/sim/world.hpp"

namespace kestrel::sim {

/// Which vehicle model flies: the vehicle as its low-level controller
/// presents it (first-order lags, MavDynamics), or a rigid body with rotors
/// and an onboard attitude controller (RigidBodyDynamics).
enum class DynamicsModel { Lagged, RigidBody };

struct SimConfig {
  LidarConfig lidar;
  ImuConfig imu;
  GnssConfig gnss;
  MavConfig mav;  ///< the lagged model; its limits, drag and gear also the rigid body's
  DynamicsModel dynamics = DynamicsModel::Lagged;
  RigidBodyConfig rigid_body;  ///< used with DynamicsModel::RigidBody
  WindConfig wind;
  double physics_rate_hz = 400.0;  ///< RK4 steps per second (>= 200)
  double body_radius = 0.5;        ///< m, the vehicle's collision sphere about base_link
  double history = 5.0;            ///< s of truth kept for truth_at()
  uint64_t seed = 1;
  void validate() const;
};

/// A collision starts when the body sphere first touches geometry other than
/// the ground, and ends when it is clear again.
struct CollisionEvent {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  bool with_actor = false;
};

class Simulator : public GroundTruthSource {
 public:
  using ScanFn = std::function<void(ScanPtr)>;
  using ImuFn = std::function<void(const ImuSample&)>;
  using GnssFn = std::function<void(const GnssFix&)>;
  using ProgressFn = std::function<void(const ScanProgress&)>;
  /// base_link pose in map as a function of time (kinematic mode).
  using MotionFn = std::function<Pose(double t)>;

  /// Starts at time 0, landed at the world's start pose, motors armed but idle.
  Simulator(WorldPtr world, const SimConfig& config);
  Simulator(const Simulator&) = delete;  // a sweep in progress points at its LiDAR model
  Simulator& operator=(const Simulator&) = delete;

  /// Kinematic mode: from now on base_link follows `motion` (velocity,
  /// acceleration and angular rate by central differences); commands are
  /// ignored. Must be smooth (C2) for the IMU to make sense.
  void set_kinematic(MotionFn motion);
  bool kinematic() const { return static_cast<bool>(motion_); }

  /// Integrates up to t_end and emits every sample stamped in (time(), t_end]:
  /// a scan at the end of its sweep, IMU and GNSS at their instants, in time
  /// order. Callbacks may be empty; without on_scan no rays are cast (the
  /// random streams stay as if they had been). Throws std::invalid_argument
  /// if t_end < time(). With on_progress (and on_scan), the sweep under way
  /// is reported once at the end of the call if columns were fired in it.
  void advance(double t_end, const ScanFn& on_scan, const ImuFn& on_imu, const GnssFn& on_gnss = {},
               const ProgressFn& on_progress = {});
  /// The latest low-level command, held until the next one. A command with a
  /// NaN or infinite field is rejected (the previous one stays in force) and
  /// counted in rejected_commands().
  void command(const AttitudeCommand& cmd);
  int rejected_commands() const { return rejected_commands_; }

  double time() const { return t_; }
  /// RK4 steps (or kinematic truth samples) taken so far.
  uint64_t physics_steps() const { return step_count_; }
  const World& world() const { return *world_; }
  const SimConfig& config() const { return config_; }
  const LidarModel& lidar() const { return lidar_; }
  Iso3 lidar_extrinsic() const { return config_.lidar.extrinsic; }
  const MavState& mav_state() const { return mav_->state(); }
  /// The vehicle model flying (MavDynamics or RigidBodyDynamics).
  const VehicleDynamics& dynamics() const { return *mav_; }
  const std::vector<CollisionEvent>& collision_events() const { return collision_events_; }
  bool in_collision() const { return in_collision_; }

  // GroundTruthSource
  TruthState truth() const override;
  /// Interpolated within the kept history; clamped to its ends.
  TruthState truth_at(double t) const override;
  /// Distance from the body sphere's surface to the nearest non-ground geometry.
  double clearance() const override;
  int collisions() const override { return static_cast<int>(collision_events_.size()); }
  double distance_to_geometry(const Vec3& p, double within) const override;
  /// The smallest clearance() seen so far (a near miss shows here).
  double min_clearance() const { return min_clearance_; }

 private:
  void physics_step();
  void record_truth(const TruthState& s);
  void check_collision(const TruthState& s);
  TruthState kinematic_truth(double t) const;
  TruthState dynamic_truth() const;
  Iso3 lidar_pose_at(double t) const;
  double physics_dt() const { return 1.0 / config_.physics_rate_hz; }

  WorldPtr world_;
  SimConfig config_;
  Rng lidar_rng_, imu_rng_, gnss_rng_, wind_rng_;  // before the models that draw from them
  LidarModel lidar_;
  ImuModel imu_;
  GnssModel gnss_;
  std::unique_ptr<VehicleDynamics> mav_;
  WindModel wind_;
  MotionFn motion_;
  AttitudeCommand cmd_;
  double t_ = 0.0;
  uint64_t step_count_ = 0;
  uint64_t scan_seq_ = 0;
  /// The sweep of scan_seq_ + 1, cast as far as the vehicle's path is known
  /// while someone listens for scans.
  std::optional<LidarModel::SweepInProgress> sweep_;
  size_t progress_reported_ = 0;  ///< points of sweep_ already reported to on_progress
  uint64_t imu_count_ = 0;
  Vec3 imu_last_velocity_ = Vec3::Zero();  ///< truth velocity at the previous IMU sample (dynamic mode)
  uint64_t gnss_count_ = 0;
  std::deque<TruthState> history_;
  std::vector<CollisionEvent> collision_events_;
  bool in_collision_ = false;
  bool has_terrain_ = false;  ///< the world has ground meshes: rough ground under the gear
  double clearance_ = 0.0;
  double min_clearance_ = INFINITY;
  int rejected_commands_ = 0;
};

}  // namespace kestrel::sim
