#include "kestrel/telemetry/flight_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "kestrel/telemetry/channels.hpp"

namespace kestrel::telemetry {
namespace {
using J = nlohmann::json;

J stamp(double t) {
  const uint64_t ns = to_ns(t);
  return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}};
}
J xyz(const Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
J quat(const Quat& q) { return {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }
J pose(const Vec3& p, const Quat& q) { return {{"position", xyz(p)}, {"orientation", quat(q)}}; }
J identity_pose() { return pose(Vec3::Zero(), Quat::Identity()); }
J color(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
Quat yaw_quat(double yaw) { return Quat(Eigen::AngleAxisd(std::isfinite(yaw) ? yaw : 0.0, Vec3::UnitZ())); }
J field(const char* name, int offset) { return {{"name", name}, {"offset", offset}, {"type", 7}}; }  // FLOAT32

std::string dump(const J& j) { return j.dump(-1, ' ', false, J::error_handler_t::replace); }

// dump(m) with m["data"] = payload, a base64 string of up to a megabyte: its
// characters never need escaping, so it is put in the text as it is instead
// of passing through the serializer's escaping character by character. The
// bytes are the same as dump's.
std::string dump_with_data(J m, const std::string& payload) {
  static const std::string kMark = "kestrel:payload";
  m["data"] = kMark;
  std::string text = dump(m);
  const size_t at = text.find("\"" + kMark + "\"");
  if (at == std::string::npos) throw std::logic_error("flight encoder: payload mark missing from the message");
  text.replace(at + 1, kMark.size(), payload);
  return text;
}

// A scene entity with every array present: some viewers index them unchecked.
J entity(double t, const std::string& id) {
  return {{"timestamp", stamp(t)}, {"frame_id", "map"},    {"id", id},          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false}, {"metadata", J::array()}, {"arrows", J::array()}, {"cubes", J::array()},
          {"spheres", J::array()}, {"cylinders", J::array()}, {"lines", J::array()}, {"triangles", J::array()},
          {"texts", J::array()},   {"models", J::array()}};
}
J line(int type, const J& points, double thickness, const J& c) {
  return {{"type", type},          {"pose", identity_pose()}, {"thickness", thickness}, {"scale_invariant", false},
          {"points", points},      {"color", c},              {"colors", J::array()},  {"indices", J::array()}};
}
J transform(double t, const char* parent, const char* child, const Iso3& T) {
  const Quat q(T.rotation());
  return {{"timestamp", stamp(t)}, {"parent_frame_id", parent}, {"child_frame_id", child},
          {"translation", xyz(T.translation())}, {"rotation", quat(q.normalized())}};
}
int foxglove_level(LogLevel l) {
  switch (l) {
    case LogLevel::Debug: return 1;
    case LogLevel::Info: return 2;
    case LogLevel::Warn: return 3;
    case LogLevel::Error: return 4;
  }
  return 0;
}

}  // namespace

uint64_t to_ns(double t) { return t > 0 && std::isfinite(t) ? static_cast<uint64_t>(std::llround(t * 1e9)) : 0; }

std::string base64(const void* data, size_t n) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const uint8_t*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += {a[v >> 18], a[(v >> 12) & 63], a[(v >> 6) & 63], a[v & 63]};
  }
  if (i + 1 == n) {
    const uint32_t v = p[i] << 16;
    out += {a[v >> 18], a[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == n) {
    const uint32_t v = (p[i] << 16) | (p[i + 1] << 8);
    out += {a[v >> 18], a[(v >> 12) & 63], a[(v >> 6) & 63], '='};
  }
  return out;
}

void FlightEncoder::on_start(const FlightInfo& info) {
  info_ = info;
  sink_.publish(topic::kLog, 0, dump({{"timestamp", stamp(0)}, {"level", 2}, {"message", "flight started: " + info.mission},
                                      {"name", "executive"}, {"file", ""}, {"line", 0}}));
  // The geofence's edges, when the config sets one a viewer can show.
  const Box& g = info.geofence;
  if ((g.max - g.min).maxCoeff() > 1e3) return;
  J pts = J::array();
  for (int e = 0; e < 12; ++e) {
    // Edge e runs along axis e/4 between two corners that differ only in that axis.
    const int axis = e / 4, a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    Vec3 p = g.min;
    if (e & 1) p[a1] = g.max[a1];
    if (e & 2) p[a2] = g.max[a2];
    Vec3 q = p;
    q[axis] = g.max[axis];
    pts.push_back(xyz(p));
    pts.push_back(xyz(q));
  }
  J ent = entity(0, "geofence");
  ent["lines"].push_back(line(2, pts, 0.05, color(1, 0.6, 0, 1)));
  sink_.publish(topic::kGeofence, 0, dump({{"deletions", J::array()}, {"entities", {ent}}}));
}

void FlightEncoder::on_scan(double t, const ScanPtr& scan) {
  if (opts_.scan_every <= 0 || scans_++ % static_cast<uint64_t>(opts_.scan_every) != 0) return;
  const size_t n = scan->points.size();
  const size_t step = opts_.max_scan_points > 0 ? std::max<size_t>(1, (n + opts_.max_scan_points - 1) / opts_.max_scan_points) : 1;
  std::vector<float> buf;
  buf.reserve(n / step * 4 + 4);
  for (size_t i = 0; i < n; i += step) {
    const LidarPoint& p = scan->points[i];
    buf.insert(buf.end(), {p.x, p.y, p.z, p.intensity});
  }
  J m = {{"timestamp", stamp(t)},
         {"frame_id", "lidar"},
         {"pose", identity_pose()},
         {"point_stride", 16},
         {"fields", {field("x", 0), field("y", 4), field("z", 8), field("intensity", 12)}}};
  sink_.publish(topic::kScan, to_ns(t), dump_with_data(std::move(m), base64(buf.data(), buf.size() * sizeof(float))));
}

void FlightEncoder::on_map(double t, const ObstacleMapPtr& map) {
  if (t - last_map_ < opts_.map_period) return;
  last_map_ = t;
  const auto& c = map->centres();
  J m = {{"timestamp", stamp(t)},
         {"frame_id", "map"},
         {"pose", identity_pose()},
         {"point_stride", 12},
         {"fields", {field("x", 0), field("y", 4), field("z", 8)}}};
  static_assert(sizeof(Vec3f) == 12, "voxel centres are packed x, y, z floats");
  sink_.publish(topic::kObstacles, to_ns(t), dump_with_data(std::move(m), base64(c.data(), c.size() * sizeof(Vec3f))));
}

void FlightEncoder::on_plan(double t, const std::vector<Vec3>& path) {
  J u = {{"deletions", J::array()}, {"entities", J::array()}};
  if (path.size() < 2) {
    u["deletions"].push_back({{"timestamp", stamp(t)}, {"type", 0}, {"id", "planned_path"}});
  } else {
    J pts = J::array();
    for (const Vec3& p : path) pts.push_back(xyz(p));
    J ent = entity(t, "planned_path");
    ent["lines"].push_back(line(0, pts, 0.05, color(0.1, 0.9, 0.2, 1)));
    u["entities"].push_back(ent);
  }
  sink_.publish(topic::kPlannedPath, to_ns(t), dump(u));
}

void FlightEncoder::on_state(double t, const VehicleState& s) {
  if (flown_.empty() || (flown_.back().position - s.position).norm() >= opts_.path_spacing)
    flown_.push_back({s.position, s.orientation});
  if (t - last_state_ >= opts_.state_period) {
    last_state_ = t;
    const uint64_t ns = to_ns(t);
    sink_.publish(topic::kPose, ns, dump({{"timestamp", stamp(t)}, {"frame_id", "map"}, {"pose", pose(s.position, s.orientation)}}));
    Iso3 T = Iso3::Identity();
    T.linear() = s.orientation.normalized().toRotationMatrix();
    T.translation() = s.position;
    sink_.publish(topic::kTf, ns, dump(transform(t, "map", "base_link", T)));
    sink_.publish(topic::kTf, ns, dump(transform(t, "base_link", "lidar", info_.T_base_lidar)));
    sink_.publish(topic::kEstimator, ns,
                  dump({{"timestamp", stamp(t)}, {"position", xyz(s.position)}, {"velocity", xyz(s.velocity)},
                        {"acceleration", xyz(s.acceleration)}, {"yaw", s.yaw()}, {"speed", s.velocity.norm()}}));
  }
  if (t - last_path_ >= opts_.path_period) {
    last_path_ = t;
    J poses = J::array();
    for (const Pose& p : flown_) poses.push_back(pose(p.position, p.orientation));
    sink_.publish(topic::kFlownPath, to_ns(t), dump({{"timestamp", stamp(t)}, {"frame_id", "map"}, {"poses", poses}}));
  }
}

void FlightEncoder::on_waypoint(double t, const Waypoint& wp, const std::string& phase, const std::string& mode) {
  const uint64_t ns = to_ns(t);
  sink_.publish(topic::kWaypoint, ns,
                dump({{"timestamp", stamp(t)}, {"frame_id", "map"}, {"pose", pose(wp.position, yaw_quat(wp.yaw))}}));
  sink_.publish(topic::kMission, ns,
                dump({{"timestamp", stamp(t)}, {"mission", info_.mission}, {"phase", phase}, {"mode", mode},
                      {"waypoint", xyz(wp.position)}, {"waypoint_yaw", wp.yaw}}));
}

void FlightEncoder::on_event(double t, LogLevel level, const std::string& source, const std::string& msg) {
  sink_.publish(topic::kLog, to_ns(t), dump({{"timestamp", stamp(t)}, {"level", foxglove_level(level)}, {"message", msg},
                                             {"name", source}, {"file", ""}, {"line", 0}}));
}

}  // namespace kestrel::telemetry
