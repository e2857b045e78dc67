#pragma once
// Ouster's documented range-to-XYZ ("Lidar Range to XYZ"): for beam i in
// the column of measurement id m, with n = lidar_origin_to_beam_origin_mm,
//   theta_encoder = 2 pi (1 - m / columns_per_frame)
//   theta_azimuth = -2 pi beam_azimuth_angles[i] / 360
//   phi           =  2 pi beam_altitude_angles[i] / 360
//   x = (r - n) cos(theta_encoder + theta_azimuth) cos(phi) + n cos(theta_encoder)
//   y = (r - n) sin(theta_encoder + theta_azimuth) cos(phi) + n sin(theta_encoder)
//   z = (r - n) sin(phi)
// in the lidar frame (mm), then lidar_to_sensor_transform to the sensor
// frame. Sense of rotation: theta_encoder falls as m grows, so the head
// turns clockwise seen from above (against the right-hand sense about +z);
// m = 0 looks along the lidar frame's +x, which is the sensor frame's -x
// (the connector side) under the usual 180-degree lidar_to_sensor yaw.
#include <cstdint>
#include <vector>

#include "sensor_info.hpp"

namespace kestrel::ouster {

class BeamProjection {
 public:
  explicit BeamProjection(const SensorInfo& s);
  /// The return at range_mm in the sensor frame, metres. range_mm must exceed
  /// lidar_origin_to_beam_origin_mm (see has_return).
  Vec3 point(int beam, int measurement_id, uint32_t range_mm) const;
  /// False for no return (range 0) and for ranges inside the beam origin.
  bool has_return(uint32_t range_mm) const { return range_mm > min_range_mm_; }
  /// Beam index sorted by altitude: 0 = the lowest beam (LidarPoint::ring).
  uint16_t ring(int beam) const { return ring_[size_t(beam)]; }

 private:
  struct Beam {
    double cos_alt, sin_alt, cos_az, sin_az;
  };
  std::vector<Beam> beams_;
  std::vector<double> cos_enc_, sin_enc_;  ///< per measurement id
  std::vector<uint16_t> ring_;
  double n_mm_, radial_mm_, z_mm_;
  uint32_t min_range_mm_;
  Iso3 lidar_to_sensor_;
};

}  // namespace kestrel::ouster
