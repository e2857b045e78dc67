// ROS 2 recordings: an MCAP file whose two channels carry CDR-encoded
// sensor_msgs/msg/PointCloud2 and sensor_msgs/msg/Imu.
#include <set>
#include <stdexcept>

#include "mcap_reader.hpp"
#include "ordered_source.hpp"
#include "recording_files.hpp"
#include "ros2_messages.hpp"

namespace kestrel::recordings {
namespace {

constexpr const char* kCloudType = "sensor_msgs/msg/PointCloud2";
constexpr const char* kImuType = "sensor_msgs/msg/Imu";

class McapSource final : public OrderedSource {
 public:
  McapSource(const std::string& path, const SourceOptions& o)
      : OrderedSource("MCAP file '" + path + "'", o), reader_(path) {
    // Channel ids per topic (a recorder may open a topic more than once).
    const McapDefinitions defs = reader_.all_definitions();
    std::vector<std::pair<std::string, std::string>> listed;
    for (const auto& [id, c] : defs.channels) {
      const auto schema = defs.schemas.find(c.schema_id);
      const std::string type = schema == defs.schemas.end() ? "no schema" : schema->second.name;
      listed.emplace_back(c.topic, type + ", " + c.message_encoding);
      const bool lidar = c.topic == o.lidar_topic, imu = !o.imu_topic.empty() && c.topic == o.imu_topic;
      if (!lidar && !imu) continue;
      const char* want = lidar ? kCloudType : kImuType;
      if (type != want || c.message_encoding != "cdr")
        throw std::runtime_error(describe() + ", topic '" + c.topic + "' carries " + type + " encoded as '" +
                                 c.message_encoding + "', not " + want + " encoded as 'cdr'");
      (lidar ? lidar_ids_ : imu_ids_).insert(c.id);
    }
    require_topic(o.lidar_topic, !lidar_ids_.empty(), listed);
    if (!o.imu_topic.empty()) require_topic(o.imu_topic, !imu_ids_.empty(), listed);
  }

 private:
  void require_topic(const std::string& topic, bool found, const std::vector<std::pair<std::string, std::string>>& listed) const {
    if (!found) throw std::runtime_error(describe() + " has no topic '" + topic + "'; " + topic_list(listed));
  }

  bool read_message(RawMessage* raw) override {
    McapMessage m;
    while (reader_.next(&m)) {
      const bool lidar = lidar_ids_.count(m.channel_id) > 0;
      if (!lidar && !imu_ids_.count(m.channel_id)) continue;
      raw->topic = lidar ? RawMessage::Topic::Lidar : RawMessage::Topic::Imu;
      try {
        if (lidar) {
          raw->bytes.assign(m.data, m.data + m.size);
          raw->cloud = decode_point_cloud2(raw->bytes.data(), raw->bytes.size());
        } else {
          raw->imu = decode_imu(m.data, m.size);
        }
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(where(raw->topic) + ": a message that does not decode: " + e.what());
      }
      return true;
    }
    return false;
  }

  McapReader reader_;
  std::set<uint16_t> lidar_ids_, imu_ids_;
};

}  // namespace

std::unique_ptr<SensorSource> open_mcap_source(const std::string& path, const SourceOptions& options) {
  return std::make_unique<McapSource>(path, options);
}

}  // namespace kestrel::recordings
