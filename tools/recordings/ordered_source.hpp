#pragma once
// What the ROS 1 bag and MCAP sources share: each reads its file's messages
// in file order (the order the recorder received them); this turns them into
// sweeps and IMU samples, checks each topic's header stamps, and merges the
// two topics into time order.
#include <deque>
#include <set>
#include <vector>

#include "imu_message.hpp"
#include "point_cloud.hpp"
#include "sensor_source.hpp"

namespace kestrel::recordings {

struct RawMessage {
  enum class Topic { Lidar, Imu } topic = Topic::Lidar;
  PointCloudMessage cloud;  ///< Lidar: its data may point into `bytes`
  std::vector<uint8_t> bytes;
  ImuMessage imu;
};

class OrderedSource : public SensorSource {
 public:
  bool next(SensorEvent* event) override;
  std::string describe() const override { return what_; }
  std::vector<std::string> take_warnings() override;

 protected:
  /// `what`: "ROS 1 bag 'F'" or "MCAP file 'F'", for every message.
  OrderedSource(std::string what, SourceOptions options);
  /// The next message on one of the two topics, in file order; false at the end.
  virtual bool read_message(RawMessage* message) = 0;
  const SourceOptions& options() const { return options_; }
  /// "ROS 1 bag 'F', topic 'T'": the start of every error about a topic.
  std::string where(RawMessage::Topic topic) const;

 private:
  struct Stream {
    std::deque<SensorEvent> queue;
    size_t count = 0;      ///< messages read
    double last_stamp = 0; ///< header stamp of the last one
    double last_key = -1e300;  ///< time of the last event (sweeps by their end)
    double first_stamp = 0;
  };
  void take(RawMessage& m);
  void check_stamp(RawMessage::Topic topic, Stream& s, double stamp);
  void warn_once(const std::string& key, const std::string& text);

  std::string what_;
  SourceOptions options_;
  Stream lidar_, imu_;
  bool end_ = false;
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
};

/// A "Topics in the file: ..." list for the missing-topic error.
std::string topic_list(const std::vector<std::pair<std::string, std::string>>& topics_and_types);

}  // namespace kestrel::recordings
