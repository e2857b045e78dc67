#include "kestrel/recording_meta.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace kestrel {

nlohmann::json recorded_pose(const Pose& p) {
  return nlohmann::json::array({p.position.x(), p.position.y(), p.position.z(), p.orientation.w(),
                                p.orientation.x(), p.orientation.y(), p.orientation.z()});
}

Pose recorded_pose(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 7) throw std::runtime_error("a pose is 7 numbers [x, y, z, qw, qx, qy, qz]");
  double v[7];
  for (int i = 0; i < 7; ++i) {
    // is_number before get: converting a string or null would throw a less
    // telling message, and a non-finite value would poison the whole replay.
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      throw std::runtime_error("pose element " + std::to_string(i) + " is not a finite number: " + j[i].dump());
    v[i] = j[i].get<double>();
  }
  const Quat q(v[3], v[4], v[5], v[6]);
  if (!(q.norm() > 1e-9)) throw std::runtime_error("pose quaternion has zero length");
  Pose p;
  p.position = Vec3(v[0], v[1], v[2]);
  p.orientation = q.normalized();
  return p;
}

RecordingMeta read_recording_meta(const nlohmann::json& meta) {
  RecordingMeta m;
  auto pose_field = [&](const char* key) -> std::optional<Pose> {
    if (!meta.contains(key)) return std::nullopt;
    try {
      return recorded_pose(meta[key]);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string(key) + ": " + e.what());
    }
  };
  m.lidar_extrinsic = pose_field("lidar_extrinsic");
  m.initial_pose = pose_field("initial_pose");
  if (meta.contains("scan_decimation")) {
    // The recorder's schema bound (framework_schemas.cpp). Checked as an
    // integer first: converting 1e30 to int is undefined behaviour.
    const nlohmann::json& d = meta["scan_decimation"];
    if (!d.is_number_integer() || d.get<long long>() < 0 || d.get<long long>() > 1000)
      throw std::runtime_error("scan_decimation is not an integer in [0, 1000]: " + d.dump());
    m.scan_decimation = d.get<int>();
  }
  return m;
}

}  // namespace kestrel
