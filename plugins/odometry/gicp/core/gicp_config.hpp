#pragma once
// Settings of the GICP baseline, shared by the sequence odometry
// (gicp_odometry.hpp) and the two-scan registration (gicp_pair.hpp).

namespace kestrel::gicp {

struct GicpConfig {
  double scan_voxel = 0.5;          ///< m, voxel filter of the registered sweep
  double map_voxel = 0.3;           ///< m, voxel filter of the local map (and of a pair's target)
  double max_correspondence = 1.0;  ///< m, GICP correspondence gate, also the inlier gate of the fitness
  int max_iterations = 20;          ///< GICP iterations per alignment
  int k_correspondences = 20;       ///< neighbours for the GICP covariances
  /// GICP stops once an iteration changes no translation entry by more than
  /// this (m) and no rotation-matrix entry by more than rotation_epsilon; an
  /// alignment counts as converged only if it stopped that way (not at
  /// max_iterations). 0.1 mm: as accurate as 1e-6 on the test flights, in
  /// about 60 % of the time, and without failing sweeps that only crept.
  double transformation_epsilon = 1e-4;
  double rotation_epsilon = 2e-3;   ///< PCL's own default for GICP
  /// The fitness gates. Aligned KITTI submaps (real, noisy) keep 75-92 % of
  /// their points within 1 m of the target at an RMS of 0.14-0.18 m, while
  /// the wrong minima GICP converges to from 15 degrees off keep 37-49 % at
  /// 0.35-0.39 m; synthetic sweeps align at 0.02-0.03 m.
  double min_inlier_ratio = 0.5;    ///< fraction of the source within max_correspondence of the target
  double max_inlier_rms = 0.25;     ///< m, point-to-plane RMS of those inliers
  double point_noise = 0.01;        ///< m, 1 sigma of a residual along a normal (the information's weight)
  int deskew_passes = 2;            ///< align, re-deskew with the twist found, align again (1: no redo)
  double keyframe_distance = 0.5;   ///< m travelled before a new keyframe
  double keyframe_angle = 0.35;     ///< rad turned before a new keyframe
  int max_keyframes = 10;           ///< keyframes in the local map
  double degeneracy_ratio = 0.02;   ///< min/max information eigenvalue ratio
  /// Pair registration only (gicp_pair.hpp; a sweep in the sequence starts
  /// from a constant-velocity prediction centimetres off and needs none of
  /// this). PCL GICP's basin is about as wide as max_correspondence: with
  /// the 1 m gate, a guess 15 degrees off puts the points 30 m out 8 m from
  /// their surfaces, beyond every gate, and GICP settles on whatever is
  /// near (on KITTI a wrong minimum keeping 37-49 % of the source). So a
  /// pair is aligned coarse to fine: pair_coarse_stages alignments before
  /// the final one, the first with both clouds voxel filtered at
  /// pair_coarse_voxel and a gate of pair_coarse_correspondence, the ones
  /// between geometrically between that and the configured
  /// scan_voxel/map_voxel/max_correspondence, each from the previous
  /// result; the final alignment is the configured one and alone decides
  /// acceptance and the information. 0 coarse stages: one alignment.
  int pair_coarse_stages = 2;
  double pair_coarse_voxel = 1.0;           ///< m, both clouds' voxel at the first stage
  double pair_coarse_correspondence = 3.0;  ///< m, the gate at the first stage
  /// A street or a corridor lets a source turned 15 degrees about the
  /// vertical slide along it instead of turning back, at any resolution:
  /// the schedule is also run from the guess turned by +-pair_yaw_start
  /// about the target's vertical through the source sensor, and the start
  /// whose final alignment keeps the most of the source wins (0: the guess
  /// alone).
  double pair_yaw_start = 0.2617993877991494;  ///< rad, 15 degrees
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

}  // namespace kestrel::gicp
