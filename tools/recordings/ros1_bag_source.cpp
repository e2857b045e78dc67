// ROS 1 recordings: a bag (format 2.0) read with librosbag's own reader, its
// two topics holding sensor_msgs/PointCloud2 and sensor_msgs/Imu.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <set>
#include <stdexcept>

#include "ordered_source.hpp"
#include "recording_files.hpp"

namespace kestrel::recordings {
namespace {

constexpr const char* kCloudType = "sensor_msgs/PointCloud2";
constexpr const char* kImuType = "sensor_msgs/Imu";

double seconds(const ros::Time& t) { return t.sec + t.nsec * 1e-9; }

class BagSource final : public OrderedSource {
 public:
  BagSource(const std::string& path, const SourceOptions& o) : OrderedSource("ROS 1 bag '" + path + "'", o) {
    try {
      bag_.open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw std::runtime_error(describe() + " cannot be read: " + e.what() +
                               " (a bag cut short loses its index: `rosbag reindex` may recover it)");
    }
    rosbag::View all(bag_);
    std::vector<std::pair<std::string, std::string>> listed;
    std::set<std::string> seen;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (!seen.insert(c->topic).second) continue;
      listed.emplace_back(c->topic, c->datatype);
    }
    std::vector<std::string> topics = {o.lidar_topic};
    if (!o.imu_topic.empty()) topics.push_back(o.imu_topic);
    for (const std::string& t : topics) {
      const char* want = t == o.lidar_topic ? kCloudType : kImuType;
      bool found = false;
      for (const auto& [topic, type] : listed) {
        if (topic != t) continue;
        found = true;
        if (type != want)
          throw std::runtime_error(describe() + ", topic '" + t + "' carries " + type + ", not " + want);
      }
      if (!found) throw std::runtime_error(describe() + " has no topic '" + t + "'; " + topic_list(listed));
    }
    view_ = std::make_unique<rosbag::View>(bag_, rosbag::TopicQuery(topics));
    it_ = view_->begin();
  }

 private:
  bool read_message(RawMessage* raw) override {
    if (it_ == view_->end()) return false;
    const rosbag::MessageInstance& m = *it_;
    raw->topic = m.getTopic() == options().lidar_topic ? RawMessage::Topic::Lidar : RawMessage::Topic::Imu;
    try {
      if (raw->topic == RawMessage::Topic::Lidar) {
        const sensor_msgs::PointCloud2::ConstPtr c = m.instantiate<sensor_msgs::PointCloud2>();
        if (!c) throw std::runtime_error("not a sensor_msgs/PointCloud2");
        raw->bytes = c->data;
        PointCloudMessage& out = raw->cloud;
        out.stamp = seconds(c->header.stamp);
        out.height = c->height;
        out.width = c->width;
        out.fields.clear();
        for (const sensor_msgs::PointField& f : c->fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
        out.is_bigendian = c->is_bigendian != 0;
        out.point_step = c->point_step;
        out.row_step = c->row_step;
        out.data = raw->bytes.data();
        out.data_size = raw->bytes.size();
      } else {
        const sensor_msgs::Imu::ConstPtr i = m.instantiate<sensor_msgs::Imu>();
        if (!i) throw std::runtime_error("not a sensor_msgs/Imu");
        ImuMessage& out = raw->imu;
        out.stamp = seconds(i->header.stamp);
        out.orientation = Quat(i->orientation.w, i->orientation.x, i->orientation.y, i->orientation.z);
        for (int k = 0; k < 9; ++k) out.orientation_covariance[k] = i->orientation_covariance[k];
        out.angular_velocity = Vec3(i->angular_velocity.x, i->angular_velocity.y, i->angular_velocity.z);
        out.linear_acceleration = Vec3(i->linear_acceleration.x, i->linear_acceleration.y, i->linear_acceleration.z);
      }
      ++it_;
    } catch (const std::exception& e) {
      // librosbag's own errors (rosbag::BagException, ros::Exception) for a damaged file.
      throw std::runtime_error(where(raw->topic) + ": cannot read a message: " + e.what());
    }
    return true;
  }

  rosbag::Bag bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
};

}  // namespace

std::unique_ptr<SensorSource> open_ros1_bag_source(const std::string& path, const SourceOptions& options) {
  return std::make_unique<BagSource>(path, options);
}

}  // namespace kestrel::recordings
