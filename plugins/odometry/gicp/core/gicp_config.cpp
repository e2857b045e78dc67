#include "gicp_config.hpp"

#include <stdexcept>
#include <string>

namespace kestrel::gicp {

void GicpConfig::validate() const {
  auto req = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("gicp config: ") + what);
  };
  req(scan_voxel > 0 && map_voxel > 0, "voxel sizes must be > 0");
  req(max_correspondence > 0, "max_correspondence must be > 0");
  req(max_iterations >= 1, "max_iterations must be >= 1");
  req(k_correspondences >= 5, "k_correspondences must be >= 5");
  req(transformation_epsilon > 0, "transformation_epsilon must be > 0");
  req(rotation_epsilon > 0, "rotation_epsilon must be > 0");
  req(min_inlier_ratio >= 0 && min_inlier_ratio <= 1, "min_inlier_ratio must be in [0, 1]");
  req(max_inlier_rms > 0, "max_inlier_rms must be > 0");
  req(point_noise > 0, "point_noise must be > 0");
  req(deskew_passes >= 1, "deskew_passes must be >= 1");
  req(keyframe_distance > 0 && keyframe_angle > 0, "keyframe thresholds must be > 0");
  req(max_keyframes >= 1, "max_keyframes must be >= 1");
  req(degeneracy_ratio > 0 && degeneracy_ratio < 1, "degeneracy_ratio must be in (0, 1)");
  req(pair_coarse_stages >= 0 && pair_coarse_stages <= 5, "pair_coarse_stages must be in [0, 5]");
  req(pair_coarse_voxel > 0, "pair_coarse_voxel must be > 0");
  req(pair_coarse_correspondence > 0, "pair_coarse_correspondence must be > 0");
  req(pair_yaw_start >= 0 && pair_yaw_start < 3.14159, "pair_yaw_start must be in [0, pi)");
}

}  // namespace kestrel::gicp
