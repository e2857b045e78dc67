// The synthetic recording as a ROS 1 bag, written by librosbag's own writer.
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <algorithm>
#include <cmath>

#include "synthetic_recording.hpp"

namespace kestrel::testing {

bool write_ros1_bag(const std::string& path, const SyntheticRecording& rec, const std::string& lidar_topic,
                    const std::string& imu_topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  // The recorder's order: by the time it got each message.
  size_t c = 0, i = 0;
  const bool with_imu = !imu_topic.empty();
  while (c < rec.clouds.size() || (with_imu && i < rec.imu.size())) {
    const bool cloud_next = c < rec.clouds.size() && (!with_imu || i >= rec.imu.size() ||
                                                      rec.clouds[c].received <= rec.imu[i].received);
    if (cloud_next) {
      const CloudRecord& r = rec.clouds[c++];
      sensor_msgs::PointCloud2 m;
      m.header.stamp = ros::Time(r.stamp);
      m.header.frame_id = "velodyne";
      m.height = r.msg.height;
      m.width = r.msg.width;
      for (const auto& f : r.msg.fields) {
        sensor_msgs::PointField pf;
        pf.name = f.name;
        pf.offset = f.offset;
        pf.datatype = f.datatype;
        pf.count = f.count;
        m.fields.push_back(pf);
      }
      m.is_bigendian = false;
      m.point_step = r.msg.point_step;
      m.row_step = r.msg.row_step;
      m.data = r.data;
      m.is_dense = true;
      bag.write(lidar_topic, ros::Time(r.received), m);
    } else {
      const ImuRecord& r = rec.imu[i++];
      sensor_msgs::Imu m;
      m.header.stamp = ros::Time(r.stamp);
      m.header.frame_id = "imu_link";
      m.orientation.w = 1;
      m.orientation_covariance[0] = -1;  // no orientation
      m.angular_velocity.x = r.gyro.x();
      m.angular_velocity.y = r.gyro.y();
      m.angular_velocity.z = r.gyro.z();
      m.linear_acceleration.x = r.accel.x();
      m.linear_acceleration.y = r.accel.y();
      m.linear_acceleration.z = r.accel.z();
      bag.write(imu_topic, ros::Time(r.received), m);
    }
  }
  bag.close();
  return true;
}

}  // namespace kestrel::testing
