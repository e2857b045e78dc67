#include "ordered_source.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kestrel::recordings {

OrderedSource::OrderedSource(std::string what, SourceOptions options)
    : what_(std::move(what)), options_(std::move(options)) {}

std::string OrderedSource::where(RawMessage::Topic topic) const {
  return what_ + ", topic '" + (topic == RawMessage::Topic::Lidar ? options_.lidar_topic : options_.imu_topic) + "'";
}

std::vector<std::string> OrderedSource::take_warnings() {
  std::vector<std::string> w;
  w.swap(warnings_);
  return w;
}

void OrderedSource::warn_once(const std::string& key, const std::string& text) {
  if (warned_.insert(key).second) warnings_.push_back(text);
}

void OrderedSource::check_stamp(RawMessage::Topic topic, Stream& s, double stamp) {
  std::ostringstream os;
  os.precision(9);
  os << where(topic) << ", message " << s.count << ": header stamp " << stamp << " s ";
  if (!std::isfinite(stamp)) throw std::runtime_error(os.str() + "is not finite");
  if (s.count > 1) {
    if (stamp < s.last_stamp) {
      os << "is " << s.last_stamp - stamp << " s before the previous message's (" << s.last_stamp
         << " s): the stamps go backwards (a sensor clock reset, or a recording of two sessions)";
      throw std::runtime_error(os.str());
    }
    if (stamp - s.last_stamp > options_.max_gap) {
      os << "is " << stamp - s.last_stamp << " s after the previous message's (" << s.last_stamp
         << " s): the stamps jump by more than the allowed " << options_.max_gap
         << " s (a clock step or lost messages; --max-gap allows longer gaps)";
      throw std::runtime_error(os.str());
    }
  } else {
    s.first_stamp = stamp;
  }
  s.last_stamp = stamp;
  // The two topics must count time on one clock.
  if (s.count == 1 && lidar_.count > 0 && imu_.count > 0 &&
      std::abs(lidar_.first_stamp - imu_.first_stamp) > kClockMismatch) {
    os.str("");
    os << what_ << ": the first LiDAR stamp (" << lidar_.first_stamp << " s, topic '" << options_.lidar_topic
       << "') and the first IMU stamp (" << imu_.first_stamp << " s, topic '" << options_.imu_topic << "') are "
       << std::abs(lidar_.first_stamp - imu_.first_stamp) << " s apart: the two sensors do not stamp on one clock";
    throw std::runtime_error(os.str());
  }
}

void OrderedSource::take(RawMessage& m) {
  Stream& s = m.topic == RawMessage::Topic::Lidar ? lidar_ : imu_;
  ++s.count;
  SensorEvent e;
  e.index = s.count;
  const std::string at = where(m.topic) + ", message " + std::to_string(s.count) + ": ";
  try {
    if (m.topic == RawMessage::Topic::Lidar) {
      check_stamp(m.topic, s, m.cloud.stamp);
      CloudConversion c = cloud_to_scan(m.cloud, options_.sweep_period);
      if (c.scan.points.empty()) {
        warn_once("empty", where(m.topic) + ": clouds without a single return are skipped (the first: message " +
                               std::to_string(s.count) + ")");
        return;
      }
      if (c.times == PointTimes::Azimuth)
        warn_once("azimuth", where(m.topic) + ": the clouds have no per-point time field (t, time or timestamp): "
                                 "point times come from each point's azimuth over a " +
                                 std::to_string(options_.sweep_period) + " s sweep, the head turning " +
                                 c.rotation_note + " as the point order shows (docs/offline-tools.md)");
      if (c.dropped > 0)
        warn_once("dropped", where(m.topic) + ": returns without a range (NaN or at the origin) are dropped (" +
                                 std::to_string(c.dropped) + " in message " + std::to_string(s.count) + ")");
      e.kind = SensorEvent::Kind::Scan;
      e.scan = std::move(c.scan);
      e.scan.seq = s.count - 1;
    } else {
      check_stamp(m.topic, s, m.imu.stamp);
      e.kind = SensorEvent::Kind::Imu;
      e.imu = to_imu_sample(m.imu);
    }
  } catch (const std::invalid_argument& x) {
    throw std::runtime_error(at + x.what());
  }
  // Sweeps are keyed by their end, which a sweep stretched by its points may
  // move back past the previous one's: the queue stays in order regardless.
  s.last_key = std::max(s.last_key, e.time());
  s.queue.push_back(std::move(e));
}

bool OrderedSource::next(SensorEvent* event) {
  const bool with_imu = !options_.imu_topic.empty();
  for (;;) {
    // The earlier of the two queues' fronts may go once the other topic has
    // reached its time (each topic's own stamps only go forward) or ended.
    Stream* first = nullptr;
    if (!lidar_.queue.empty()) first = &lidar_;
    if (!imu_.queue.empty() && (!first || imu_.queue.front().time() < first->queue.front().time())) first = &imu_;
    if (first) {
      const Stream& other = first == &lidar_ ? imu_ : lidar_;
      const bool other_used = first == &lidar_ ? with_imu : true;
      if (end_ || !other_used || other.last_key >= first->queue.front().time()) {
        *event = std::move(first->queue.front());
        first->queue.pop_front();
        return true;
      }
    } else if (end_) {
      return false;
    }
    RawMessage m;
    if (!read_message(&m)) end_ = true;
    else take(m);
  }
}

std::string topic_list(const std::vector<std::pair<std::string, std::string>>& topics) {
  if (topics.empty()) return "the file holds no topics";
  std::string s = "topics in the file:";
  for (const auto& [topic, type] : topics) s += "\n  " + topic + " (" + type + ")";
  return s;
}

}  // namespace kestrel::recordings
