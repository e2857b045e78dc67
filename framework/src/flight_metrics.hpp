#pragma once
// Figures of a run for summary.json, measured against the simulator's truth
// where there is one. Plugins never see any of this.
#include <vector>

#include "kestrel/context.hpp"
#include "kestrel/ground_truth.hpp"
#include "kestrel/trajectory.hpp"

namespace kestrel {

struct Percentiles {
  double median = 0, p95 = 0, p99 = 0, max = 0, mean = 0;
  size_t count = 0;
};
Percentiles percentiles(std::vector<double> v);
/// Distance from p to the polyline `path` (its only point if it has one; 0 if empty).
double path_distance(const Vec3& p, const std::vector<Vec3>& path);
Json to_json(const Percentiles& p);

class FlightMetrics {
 public:
  void truth(const TruthState& s, double clearance, int collisions);
  void estimate(const VehicleState& est, const TruthState& truth);
  void odometry(const Pose& odom_in_map, const TruthState& truth_then);
  /// Distance from the true position to the planned path (returned, and its maximum kept).
  double tracking(const Vec3& true_position, const std::vector<Vec3>& path);
  void plan(double plan_time_s, bool usable);
  void control_period(double wall_period_s, double nominal_s);
  void latency(double scan_to_command_s);

  int collisions() const { return collisions_; }
  double min_clearance() const { return min_clearance_; }
  double max_tracking_error() const { return max_tracking_; }
  /// Metres the vehicle has flown so far, by the truth.
  double distance_flown() const { return distance_flown_; }
  int replans() const { return static_cast<int>(plan_times_.size()); }
  Json summary() const;

 private:
  int collisions_ = 0;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  double max_tracking_ = 0;
  double vel_sq_ = 0, pos_sq_ = 0;  ///< squared velocity and position errors of the state estimate
  size_t vel_n_ = 0;
  double ate_sq_ = 0;
  size_t ate_n_ = 0;
  double distance_flown_ = 0;
  Vec3 last_p_ = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<double> plan_times_;
  int plan_failures_ = 0;
  std::vector<double> jitter_;
  std::vector<double> latency_;
};

}  // namespace kestrel
