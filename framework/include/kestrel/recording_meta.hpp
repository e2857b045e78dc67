#pragma once
// The meta record that opens a flight recording's flight.jsonl: the executive
// writes it (executive.cpp), the replay plugin and `kestrel export-sequence`
// read it back. A recording is input like any other file (a user edits it, a
// crash tears it), so reading it checks each field before converting it.
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "kestrel/types.hpp"

namespace kestrel {

/// A pose as a recording stores it: [x, y, z, qw, qx, qy, qz].
nlohmann::json recorded_pose(const Pose& p);
/// Throws std::runtime_error when J is not seven finite numbers with a
/// quaternion of non-zero length.
Pose recorded_pose(const nlohmann::json& j);

struct RecordingMeta {
  std::optional<Pose> lidar_extrinsic;  ///< LiDAR in base_link
  std::optional<Pose> initial_pose;     ///< base_link in map at start
  int scan_decimation = 1;              ///< every n-th sweep kept (0: none)
};

/// The fields of a meta record; throws std::runtime_error naming the field
/// that is malformed.
RecordingMeta read_recording_meta(const nlohmann::json& meta);

}  // namespace kestrel
