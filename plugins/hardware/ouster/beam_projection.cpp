// Range to XYZ as Ouster documents it (formula in beam_projection.hpp).
#include "beam_projection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kestrel::ouster {

BeamProjection::BeamProjection(const SensorInfo& s)
    : n_mm_(s.lidar_origin_to_beam_origin_mm),
      radial_mm_(s.beam_origin_radial_mm),
      z_mm_(s.beam_z_offset_mm),
      min_range_mm_(uint32_t(std::ceil(s.lidar_origin_to_beam_origin_mm))),
      lidar_to_sensor_(s.lidar_to_sensor) {
  const size_t H = size_t(s.pixels_per_column), W = size_t(s.columns_per_frame);
  for (size_t i = 0; i < H; ++i) {
    const double phi = 2 * M_PI * s.beam_altitude_deg[i] / 360.0;
    const double az = -2 * M_PI * s.beam_azimuth_deg[i] / 360.0;
    beams_.push_back({std::cos(phi), std::sin(phi), std::cos(az), std::sin(az)});
  }
  for (size_t m = 0; m < W; ++m) {
    const double enc = 2 * M_PI * (1.0 - double(m) / double(W));
    cos_enc_.push_back(std::cos(enc));
    sin_enc_.push_back(std::sin(enc));
  }
  std::vector<size_t> order(H);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return s.beam_altitude_deg[a] < s.beam_altitude_deg[b]; });
  ring_.resize(H);
  for (size_t k = 0; k < H; ++k) ring_[order[k]] = uint16_t(k);
}

Vec3 BeamProjection::point(int beam, int measurement_id, uint32_t range_mm) const {
  const Beam& b = beams_[size_t(beam)];
  const double ce = cos_enc_[size_t(measurement_id)], se = sin_enc_[size_t(measurement_id)];
  // cos and sin of theta_encoder + theta_azimuth by the angle-sum identities.
  const double c = ce * b.cos_az - se * b.sin_az, s = se * b.cos_az + ce * b.sin_az;
  const double d = double(range_mm) - n_mm_;
  const Vec3 lidar_mm(d * c * b.cos_alt + radial_mm_ * ce, d * s * b.cos_alt + radial_mm_ * se,
                      d * b.sin_alt + z_mm_);
  return lidar_to_sensor_ * (lidar_mm * 1e-3);
}

}  // namespace kestrel::ouster
