#include "ros2_messages.hpp"

#include "cdr_reader.hpp"

namespace kestrel::recordings {
namespace {
// std_msgs/msg/Header: builtin_interfaces/msg/Time stamp {int32 sec, uint32 nanosec}, string frame_id.
double header_stamp(CdrReader& r) {
  const int32_t sec = r.i32();
  const uint32_t nsec = r.u32();
  r.string();
  return sec + nsec * 1e-9;
}

Vec3 vector3(CdrReader& r) {
  const double x = r.f64(), y = r.f64(), z = r.f64();
  return Vec3(x, y, z);
}
}  // namespace

PointCloudMessage decode_point_cloud2(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  PointCloudMessage c;
  c.stamp = header_stamp(r);
  c.height = r.u32();
  c.width = r.u32();
  const uint32_t n = r.sequence_length(4 + 4 + 1 + 4);
  for (uint32_t i = 0; i < n; ++i) {
    PointField f;
    f.name = r.string();
    f.offset = r.u32();
    f.datatype = r.u8();
    f.count = r.u32();
    c.fields.push_back(f);
  }
  c.is_bigendian = r.boolean();
  c.point_step = r.u32();
  c.row_step = r.u32();
  const uint32_t bytes = r.sequence_length(1);
  c.data = r.bytes(bytes);
  c.data_size = bytes;
  r.boolean();  // is_dense
  return c;
}

ImuMessage decode_imu(const uint8_t* data, size_t size) {
  CdrReader r(data, size);
  ImuMessage m;
  m.stamp = header_stamp(r);
  const double x = r.f64(), y = r.f64(), z = r.f64(), w = r.f64();  // geometry_msgs/Quaternion
  m.orientation = Quat(w, x, y, z);
  for (double& v : m.orientation_covariance) v = r.f64();
  m.angular_velocity = vector3(r);
  for (int i = 0; i < 9; ++i) r.f64();
  m.linear_acceleration = vector3(r);
  for (int i = 0; i < 9; ++i) r.f64();
  return m;
}

}  // namespace kestrel::recordings
