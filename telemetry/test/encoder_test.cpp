// The MCAP log's encoding thread: a PointCloud message is exactly the JSON
// serializer's text (its base64 payload is spliced in unescaped, which is only
// right because base64 needs no escaping), and the worker runs at the nice
// value asked for without losing a message.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "kestrel/telemetry/async_observer.hpp"
#include "kestrel/telemetry/channels.hpp"
#include "kestrel/telemetry/flight_encoder.hpp"

using namespace kestrel;
using namespace kestrel::telemetry;

namespace {
struct Captured : MessageSink {
  std::vector<std::pair<std::string, std::string>> messages;
  void publish(const std::string& topic, uint64_t, std::string payload) override {
    messages.emplace_back(topic, std::move(payload));
  }
};
int my_nice() { return getpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid))); }
}  // namespace

TEST(FlightEncoder, ScanMessageIsTheSerializersTextWithThePointsInBase64) {
  Captured sink;
  FlightEncoder enc(sink, EncoderOptions{});
  auto scan = std::make_shared<Scan>();
  for (int i = 0; i < 1000; ++i) {
    LidarPoint p;
    p.x = 0.5f * i;
    p.y = -1.25f;
    p.z = 3.0f + 0.001f * i;
    p.intensity = static_cast<float>(i % 255);
    scan->points.push_back(p);
  }
  enc.on_scan(1.5, scan);
  ASSERT_EQ(sink.messages.size(), 1u);
  EXPECT_EQ(sink.messages[0].first, topic::kScan);
  const std::string& text = sink.messages[0].second;
  const nlohmann::json j = nlohmann::json::parse(text);
  // Byte for byte what the serializer makes of the same message.
  EXPECT_EQ(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), text);
  std::vector<float> xyzi;
  for (const LidarPoint& p : scan->points) xyzi.insert(xyzi.end(), {p.x, p.y, p.z, p.intensity});
  EXPECT_EQ(j.at("data").get<std::string>(), base64(xyzi.data(), xyzi.size() * sizeof(float)));
  EXPECT_EQ(j.at("frame_id"), "lidar");
  EXPECT_EQ(j.at("point_stride"), 16);
}

TEST(AsyncObserver, WorkerRunsAtItsNiceValueAndReplaysEverything) {
  struct Probe : FlightObserver {
    std::mutex mu;
    std::vector<int> nice;
    size_t states = 0;
    void on_start(const FlightInfo&) override {
      std::lock_guard<std::mutex> lock(mu);
      nice.push_back(my_nice());
    }
    void on_state(double, const VehicleState&) override {
      std::lock_guard<std::mutex> lock(mu);
      ++states;
    }
  } probe;
  const int base = my_nice();
  {
    AsyncObserver async(probe, 0, 6);  // unbounded: nothing may be dropped
    async.on_start(FlightInfo{});
    for (int k = 0; k < 5000; ++k) async.on_state(0.01 * k, VehicleState{});
    async.on_end(50.0);  // waits for the queue
    std::lock_guard<std::mutex> lock(probe.mu);
    EXPECT_EQ(probe.states, 5000u);
    EXPECT_EQ(async.dropped(), 0u);
  }
  ASSERT_EQ(probe.nice.size(), 1u);
  EXPECT_EQ(probe.nice[0], std::min(19, base + 6));
  EXPECT_EQ(my_nice(), base);
}

// An observer that throws on its worker (the MCAP log when the disk is full)
// must not take the process down with it: it is stopped and its error kept,
// and the calls after it are not replayed into a broken writer.
TEST(AsyncObserver, ThrowingObserverIsStoppedNotTheProcess) {
  struct Failing : FlightObserver {
    std::mutex mu;
    size_t states = 0;
    void on_state(double t, const VehicleState&) override {
      std::lock_guard<std::mutex> lock(mu);
      ++states;
      if (t >= 1.0) throw std::runtime_error("cannot write MCAP file 'x.mcap' (disk full?)");
    }
  } failing;
  AsyncObserver async(failing, 0);
  for (int k = 0; k < 300; ++k) async.on_state(0.01 * k, VehicleState{});
  async.on_end(3.0);
  EXPECT_EQ(async.error(), "cannot write MCAP file 'x.mcap' (disk full?)");
  std::lock_guard<std::mutex> lock(failing.mu);
  EXPECT_EQ(failing.states, 101u);  // up to the one that threw, none after
}
