#pragma once
// What Kestrel needs to know about one Ouster sensor, read from the metadata
// JSON the sensor serves (GET /api/v1/sensor/metadata) and ouster-sdk saves
// next to a pcap. Both layouts are read: the flat one of FW 2.0/2.1 and
// ouster-sdk's "legacy" files (beam_altitude_angles, data_format, ... at the
// top level) and the nested one of FW 2.2+ (beam_intrinsics,
// lidar_intrinsics, imu_intrinsics, lidar_data_format, config_params).
#include <array>
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::ouster {

/// The lidar packet layouts Kestrel decodes (udp_profile_lidar).
enum class Profile {
  Legacy,                ///< FW < 2.2 and "LEGACY": 16 measurement blocks, no packet header
  Rng19Rfl8Sig16Nir16,   ///< "RNG19_RFL8_SIG16_NIR16": packet header, column headers, footer
};
const char* to_string(Profile p);

struct SensorInfo {
  std::string source;  ///< the metadata file, for messages
  std::string prod_line;  ///< e.g. "OS-1-64" (informative; may be empty)
  Profile profile = Profile::Legacy;
  int columns_per_frame = 1024;  ///< lidar_mode's horizontal resolution
  int columns_per_packet = 16;
  int pixels_per_column = 64;    ///< beams
  int rate_hz = 10;              ///< lidar_mode's rotation rate
  std::array<int, 2> column_window{0, 1023};  ///< first and last measurement id fired (may wrap)
  std::vector<double> beam_altitude_deg;  ///< per beam, beam 0 first (the top beam)
  std::vector<double> beam_azimuth_deg;   ///< per beam: offset from the encoder angle
  double lidar_origin_to_beam_origin_mm = 0;
  /// The beam origin: radial offset in the lidar frame's xy plane (the
  /// distance n itself, or beam_to_lidar_transform's x where the file has
  /// one) and offset along the spin axis (that transform's z, else 0).
  double beam_origin_radial_mm = 0;
  double beam_z_offset_mm = 0;
  Iso3 lidar_to_sensor = Iso3::Identity();  ///< metres (the file's matrix is in mm)
  Iso3 imu_to_sensor = Iso3::Identity();    ///< metres
  int udp_port_lidar = 7502;
  int udp_port_imu = 7503;

  /// Columns a frame holds between column_window's ends (inclusive, wrapping).
  int window_columns() const;
  /// Position of measurement id `mid` in the frame's firing order (0 = the window's first column).
  int window_position(int mid) const;
  bool in_window(int mid) const { return window_position(mid) < window_columns(); }
  /// Time between two columns, s.
  double column_period() const { return 1.0 / (rate_hz * double(columns_per_frame)); }
  double frame_period() const { return 1.0 / rate_hz; }
};

/// Reads a metadata file. Throws std::runtime_error naming the file and the
/// missing or malformed field.
SensorInfo load_metadata(const std::string& path);
/// The same from text already read (`source` names it in messages).
SensorInfo parse_metadata(const std::string& text, const std::string& source);

}  // namespace kestrel::ouster
