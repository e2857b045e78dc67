#pragma once
// Two scans registered on their own (Odometry::register_scans, `kestrel
// register`): the target's points, voxel filtered at map_voxel, are the GICP
// target in the target's base_link, held still; the source is aligned onto
// them from the guess, with the same checks and information as a sweep in
// the sequence (scan_matcher.hpp). Both scans are taken as rigid, each at
// its stamp: a pair has no motion to deskew with (a cloud of one instant, a
// submap or a deskewed scan, is what this is for). Nothing here touches a
// GicpOdometry's sequence.
//
// A pair's guess may be far worse than a sequence's prediction (the
// real-data suite asks for 1 m and 15 degrees), and PCL GICP's basin is
// about its correspondence gate: so a pair is aligned coarse to fine
// (GicpConfig::pair_coarse_*), from the guess and from it turned by
// +-pair_yaw_start about the vertical, and the start whose final alignment
// (the configured one) keeps the most of the source wins. Its acceptance,
// fitness and information are the final stage's, as for a sweep.
#include <vector>

#include "gicp_config.hpp"
#include "kestrel/types.hpp"

namespace kestrel::gicp {

/// `initial`: the guess of T_target_source (base_link at source.stamp in
/// base_link at target.stamp); T_base_lidar: the LiDAR extrinsic of both.
/// Returns the refined T_target_source in `pose` (t = source.stamp), its
/// covariance [position, rotation] in the target's base_link, and
/// `degenerate` with the reason in `note`; a rejected alignment returns the
/// guess, degenerate, with no information (a covariance of about 1e6). With
/// `source_in_target`, each source point moved by
/// the result into the target's base_link (index-aligned). Throws
/// std::invalid_argument for a bad config or bad scans, naming which.
OdometryEstimate register_pair(const GicpConfig& cfg, const Iso3& T_base_lidar, const Scan& target, const Scan& source,
                               const Iso3& initial, std::vector<Vec3f>* source_in_target);

}  // namespace kestrel::gicp
