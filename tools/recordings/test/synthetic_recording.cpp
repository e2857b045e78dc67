#include "synthetic_recording.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "box_room_scans.hpp"
#include "kestrel/telemetry/flight_encoder.hpp"

namespace kestrel::testing {
namespace {

enum : uint8_t { kUint8 = 2, kUint16 = 4, kUint32 = 6, kFloat32 = 7, kFloat64 = 8 };

struct Layout {
  std::vector<recordings::PointField> fields;
  uint32_t step = 0;
};

// Each driver's fields (name, offset, type), as its PCL point type lays them out.
Layout layout_of(const RecordingSpec& s) {
  Layout l;
  auto add = [&](const char* name, uint32_t offset, uint8_t type) { l.fields.push_back({name, offset, type, 1}); };
  add("x", 0, kFloat32);
  add("y", 4, kFloat32);
  if (!s.drop_z) add("z", 8, kFloat32);
  switch (s.layout) {
    case TimeLayout::OusterT:  // ouster-ros: padding after xyz
      add("intensity", 16, kFloat32);
      add("t", 20, kUint32);
      add("reflectivity", 24, kUint16);
      add("ring", 26, kUint16);
      l.step = 32;
      break;
    case TimeLayout::VelodyneTime:
      add("intensity", 12, kFloat32);
      add("ring", 16, kUint16);
      add("time", 18, kFloat32);
      l.step = 22;
      break;
    case TimeLayout::HesaiTimestamp:
      add("intensity", 12, kFloat32);
      add("timestamp", 16, kFloat64);
      add("ring", 24, kUint16);
      l.step = 26;
      break;
    case TimeLayout::LivoxTimestampNs:
      add("intensity", 12, kFloat32);
      add("tag", 16, kUint8);
      add("line", 17, kUint8);
      add("timestamp", 18, kFloat64);
      l.step = 26;
      break;
    case TimeLayout::None:
      add("intensity", 12, kFloat32);
      l.step = 16;
      break;
  }
  return l;
}

// One field of a point, written in its datatype.
void put(std::vector<uint8_t>& d, size_t at, const recordings::PointField& f, double v) {
  uint8_t* p = d.data() + at + f.offset;
  switch (f.datatype) {
    case kUint8: *p = static_cast<uint8_t>(v); break;
    case kUint16: { const auto x = static_cast<uint16_t>(v); std::memcpy(p, &x, 2); break; }
    case kUint32: { const auto x = static_cast<uint32_t>(std::llround(v)); std::memcpy(p, &x, 4); break; }
    case kFloat32: { const auto x = static_cast<float>(v); std::memcpy(p, &x, 4); break; }
    default: std::memcpy(p, &v, 8); break;
  }
}

// The value of field `name` for a point at `p` (LiDAR frame), fired `tau` after the header stamp.
double value(const std::string& name, const RecordingSpec& s, const Vec3& p, double stamp, double tau, int ring) {
  if (name == "x" || name == "y" || name == "z") return p[name[0] - 'x'];
  if (name == "intensity") return 10 + ring;
  if (name == "ring" || name == "line") return ring;
  if (name == "t") return tau * 1e9;
  if (name == "time") return s.stamp_at_end ? tau - s.period : tau;
  if (name == "timestamp")  // Hesai: s since the epoch; Livox: ns
    return s.layout == TimeLayout::LivoxTimestampNs ? std::round((stamp + tau) * 1e9) : stamp + tau;
  return 0;  // tag, reflectivity
}

}  // namespace

Iso3 SyntheticRecording::pose_at(double t) const {
  const double dt = t - spec.t0;
  Pose p;
  p.position = spec.start + spec.velocity * dt;
  p.orientation = Quat(Eigen::AngleAxisd(spec.yaw_rate * dt, Vec3::UnitZ()));
  return p.iso();
}

SyntheticRecording make_recording(const RecordingSpec& spec) {
  SyntheticRecording rec;
  rec.spec = spec;
  const BoxRoom room;
  const Layout layout = layout_of(spec);
  double shift = 0;
  for (int k = 0; k < spec.scans; ++k) {
    if (k == spec.jump_at) shift += 5.0;
    CloudRecord c;
    const double start = spec.t0 + k * spec.period + shift;
    c.stamp = k == spec.backwards_at ? start - spec.period - 0.5 : start;
    if (spec.stamp_at_end) c.stamp += spec.period;
    c.received = start + spec.period + 0.01;
    const size_t n = static_cast<size_t>(spec.columns) * spec.rings;
    c.data.assign(n * layout.step, 0);
    c.times.resize(n);
    for (int col = 0; col < spec.columns; ++col) {
      const double tau = spec.period * col / spec.columns;
      const Iso3 T = rec.pose_at(start - shift + tau);
      // Columns start behind the sensor (azimuth pi), so that the sweep wraps through +-pi.
      const double az = M_PI + (spec.clockwise ? -1 : 1) * 2 * M_PI * col / spec.columns;
      for (int ring = 0; ring < spec.rings; ++ring) {
        const double el = (-30.0 + 60.0 * ring / (spec.rings - 1)) * M_PI / 180.0;
        const Vec3 d_lidar(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const Vec3 d = T.linear() * d_lidar;
        const Vec3 p = room.range(T.translation(), d) * d_lidar;
        // Ouster's organised rows are beams; Velodyne's order is column by column.
        const size_t i = spec.organised ? static_cast<size_t>(ring) * spec.columns + col
                                        : static_cast<size_t>(col) * spec.rings + ring;
        for (const recordings::PointField& f : layout.fields)
          put(c.data, i * layout.step, f, value(f.name, spec, p, c.stamp, tau, ring));
        c.times[i] = tau;
      }
    }
    c.msg.stamp = c.stamp;
    c.msg.height = spec.organised ? spec.rings : 1;
    c.msg.width = static_cast<uint32_t>(spec.organised ? spec.columns : n);
    c.msg.fields = layout.fields;
    c.msg.point_step = layout.step;
    c.msg.row_step = layout.step * c.msg.width;
    rec.clouds.push_back(std::move(c));
  }
  for (CloudRecord& c : rec.clouds) {
    c.msg.data = c.data.data();
    c.msg.data_size = c.data.size();
  }
  if (spec.imu_rate > 0) {
    const double end = spec.t0 + spec.scans * spec.period + 0.05;
    for (double t = spec.t0 - 0.05; t < end; t += 1.0 / spec.imu_rate) {
      ImuRecord m;
      m.stamp = m.received = t;
      m.gyro = Vec3(0, 0, spec.yaw_rate);
      // Constant velocity: the accelerometer reads gravity alone, rotated into the body (yaw only here).
      m.accel = rec.pose_at(t).linear().transpose() * Vec3(0, 0, 9.81);
      rec.imu.push_back(m);
    }
  }
  return rec;
}

std::string write_ros2_mcap(const std::string& path, const SyntheticRecording& rec, const std::string& lidar_topic,
                            const std::string& imu_topic, const std::string& compression) {
  nlohmann::json j;
  j["topics"][lidar_topic] = "sensor_msgs/msg/PointCloud2";
  if (!imu_topic.empty()) j["topics"][imu_topic] = "sensor_msgs/msg/Imu";
  struct Item {
    double received;
    nlohmann::json msg;
  };
  std::vector<Item> items;
  auto stamp = [](nlohmann::json& m, double t) {
    m["sec"] = static_cast<int64_t>(std::floor(t));
    m["nsec"] = static_cast<int64_t>(std::llround((t - std::floor(t)) * 1e9)) % 1000000000;
  };
  for (const CloudRecord& c : rec.clouds) {
    nlohmann::json m;
    m["kind"] = "cloud";
    m["topic"] = lidar_topic;
    stamp(m, c.stamp);
    m["frame_id"] = "os_lidar";
    m["height"] = c.msg.height;
    m["width"] = c.msg.width;
    for (const auto& f : c.msg.fields)
      m["fields"].push_back({{"name", f.name}, {"offset", f.offset}, {"datatype", f.datatype}, {"count", f.count}});
    m["is_bigendian"] = false;
    m["point_step"] = c.msg.point_step;
    m["row_step"] = c.msg.row_step;
    m["data"] = telemetry::base64(c.data.data(), c.data.size());
    m["is_dense"] = true;
    items.push_back({c.received, m});
  }
  if (!imu_topic.empty())
    for (const ImuRecord& r : rec.imu) {
      nlohmann::json m;
      m["kind"] = "imu";
      m["topic"] = imu_topic;
      stamp(m, r.stamp);
      m["frame_id"] = "imu";
      m["orientation"] = {0, 0, 0, 1};
      m["orientation_covariance"] = {-1, 0, 0, 0, 0, 0, 0, 0, 0};  // no orientation
      m["angular_velocity"] = {r.gyro.x(), r.gyro.y(), r.gyro.z()};
      m["linear_acceleration"] = {r.accel.x(), r.accel.y(), r.accel.z()};
      items.push_back({r.received, m});
    }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.received < b.received; });
  for (Item& i : items) {
    i.msg["log_ns"] = std::to_string(static_cast<int64_t>(std::llround(i.received * 1e9)));
    j["messages"].push_back(std::move(i.msg));
  }
  const std::string json_path = path + ".json";
  std::ofstream(json_path) << j.dump();
  const std::string cmd = std::string(KESTREL_NODE) + " " + KESTREL_SOURCE_DIR + "/tests/js/write_ros2_mcap.js '" +
                          json_path + "' '" + path + "' " + compression + " 2>&1";
  std::string output;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "cannot run " + cmd;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) output.append(buf, n);
  const int rc = pclose(p);
  return rc == 0 ? "" : cmd + ":\n" + output;
}

}  // namespace kestrel::testing
