#pragma once
// Configuration of the MARS odometry core: a plain struct with defaults,
// validated in one place (validate()).
#include <string>

#include "input_filter.hpp"
#include "surfel_map.hpp"

namespace kestrel::mars {

enum class RobustLoss { Cauchy, Huber, None };

struct MarsConfig {
  GridSpec grid;                  ///< resolutions and levels of scan and map surfels
  odom::InputFilterConfig input;  ///< returns dropped before anything else (input_filter.hpp)
  // Window, rounds and keyframe spacing are the MARS authors' own settings
  // for the DRZ Living Lab (the paper's odometry figure): AIS-Bonn/
  // lidar_mars_registration, config/drz.cfg: scene_map_window 3,
  // max_iterations 3, min_keyframe_distance 1 m. Against the 4 / 6 / 0.5 m
  // used before, indoor_gate flies on about 12 % less CPU (MARS's time per
  // sweep 9.5 -> 7.5 ms) for an ATE of 12 instead of 9 mm.
  int window_scans = 3;           ///< scans registered together in the sliding window
  double knot_spacing = 0.1;      ///< s, spline knot spacing (one knot per 10 Hz sweep)
  int segments = 16;              ///< intra-scan time segments per sweep
  int min_surfel_points = 8;      ///< points a cell needs to form a surfel
  int max_keyframes = 10;         ///< keyframes forming the local map (memory bound)
  double keyframe_distance = 1.0; ///< m travelled before the latest scan becomes a keyframe
  double keyframe_angle = 0.35;   ///< rad turned before the latest scan becomes a keyframe
  RobustLoss loss = RobustLoss::Cauchy;
  double loss_scale = 2.0;        ///< robust loss scale, in Mahalanobis units (sigmas)
  int iterations = 3;             ///< association / relinearisation rounds per scan, at most
  int solver_iterations = 4;      ///< Ceres LM iterations per round
  /// Early exit of the rounds: stop once a round moved the newest scan's end
  /// pose by less than both (0 disables: every round runs). Rounds converge
  /// linearly (IRLS weights), each shrinking the update about tenfold; the
  /// exit must be this tight, as the pose a keyframe is inserted with stays
  /// in the map: an exit at 1 mm / 0.2 mrad (two rounds) left a bias that
  /// doubled the height drift of closed-loop flights. With `iterations` 3
  /// it ends about a third of the sweeps (those that need a fourth round
  /// run into the cap instead).
  double convergence_position = 2e-4;  ///< m
  double convergence_rotation = 2e-5;  ///< rad
  /// The convergence basin (coarse_align.hpp): Gauss-Newton steps of the
  /// rigid coarse-to-fine alignment per level, at most (0: no coarse stage),
  /// and the association search radius on the coarsest level.
  int basin_steps = 30;
  double basin_radius = 2.0;  ///< m
  double surfel_noise_floor = 0.01;  ///< m, std added to every surfel covariance
  /// Weight of a surfel pair's residual along its extended directions (a
  /// plane's in-plane axes: registration.cpp, pair_information): 1 is MARS
  /// as published, 0 plane-to-plane.
  double extent_weight = 1.0;
  double smoothness_position = 0.005;  ///< m, std of the spline's second difference (motion prior)
  double smoothness_rotation = 0.005;  ///< rad, same for rotation
  /// Huber scale of the motion prior, in its sigmas (0: quadratic, the
  /// default). Beyond it the prior's pull stays constant, so a sweep whose
  /// data disagree with the predicted motion (a bump in a recording) follows
  /// the data. Off in flight: the MAV's own accelerations reach 3 sigmas of
  /// the 5 mm prior, and a Huber prior there let the window's trajectory
  /// wander (indoor_gate seed 7 failed on an odometry jump); large prediction
  /// errors are the coarse alignment's (coarse_align.hpp).
  double smoothness_loss = 0.0;
  double imu_tilt_std = 0.01;     ///< rad, std of the IMU's roll/pitch as a prior on the spline, where the source reports none (0: LiDAR only)
  /// The rotation between sweeps predicted by integrating the gyro (the MARS
  /// authors' orientation compensation) instead of a constant rate.
  bool imu_rotation_prediction = true;
  /// How many surfel residuals count as one independent measurement, for
  /// the reported covariance only (registration.cpp): the errors made on
  /// independent simulated pairs (mean NEES) match the covariance with it.
  double residual_correlation = 4.0;
  /// min/max information eigenvalue, and min/max translation localizability
  /// (RegistrationResult::localizability), below which a direction is degenerate.
  double degeneracy_ratio = 0.02;
  /// Along the translation directions the last sweep left unlocalizable,
  /// the estimator's position (which carries them on the IMU) is a prior of
  /// the solve at the sweep's end (axis_prior.hpp), and only the pairs that
  /// constrain them strongly count there (as with drop_weak_terms). Beside
  /// the motion prior, which alone would carry a tunnel's axis at the last
  /// velocity while the vehicle brakes or turns back, it outweighs that
  /// constant-velocity prediction. The reported information stays the scans' alone, as it
  /// is where the motion prior shapes the pose. Off by default: MARS as
  /// published, and pair registration has no estimator.
  bool degenerate_prior = false;
  /// m: the prior's standard deviation at the sweep's end. Data that
  /// constrain the direction strongly (a cabinet's end in a tunnel) still
  /// move the pose.
  double degenerate_prior_sigma = 0.01;
  /// Along a direction held to the estimator's position, the reported pose
  /// is where the sweep's own pairs place it (RegistrationResult::scan_step
  /// from the held solution), beside their information. Off, the held
  /// position itself goes out: it is the estimator's own prediction, and the
  /// estimator, fusing it at the scans' covariance, confirms itself. It
  /// stops correcting its drift along the axis: tunnel seeds 20 and 77 flew
  /// 7.6 and 9.8 m past their goals on a 0.03 m/s^2 accelerometer bias error.
  bool held_axis_from_scans = true;
  /// m: no further than this from the held position (the surfel pairs'
  /// basin: beyond it the linearisation says nothing), and only where the
  /// pairs' sd along the direction is within it too.
  double held_axis_max_step = 0.5;
  /// Along the translation directions the last sweep left unlocalizable,
  /// count only the pairs that constrain them strongly (X-ICP's
  /// localizability, Tuna et al., T-RO 2023), in the rounds and in the
  /// reported information, and of a line pair (below extent_weight 1) only
  /// its narrowest direction. A tunnel's wall pairs each add a little along
  /// the axis, from their normals' tilt by noise and the ring pattern, and a
  /// beam's trace lies where the sensor put it: summed they hold the pose at
  /// "not moved" (docs/simulator.md, tunnel); the axis is then the motion
  /// prior's and the strong pairs' (a cabinet, the portal). Off: MARS as
  /// published.
  bool drop_weak_terms = false;
  int threads = 1;                ///< Ceres threads
  /// Threads that build a sweep's surfels, associate and deskew it (the
  /// caller's included). Any count gives the same estimate, bit for bit.
  int workers = 2;
  /// Nice increment of the thread that builds a streamed sweep's surfels
  /// while the head still fires it (SweepStream): it should take idle
  /// time, not the registration's or the flight loop's.
  int stream_nice = 10;

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

RobustLoss parse_robust_loss(const std::string& name);

}  // namespace kestrel::mars
