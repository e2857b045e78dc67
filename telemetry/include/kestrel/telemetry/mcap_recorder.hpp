#pragma once
// The flight log as MCAP (recorder key `mcap`): the live console's channels
// and schemas, written by a worker thread so that compression and disk never
// sit on the control path. Nothing is dropped (the queue is unbounded).
#include <memory>
#include <string>

#include "kestrel/telemetry/async_observer.hpp"
#include "kestrel/telemetry/flight_encoder.hpp"
#include "kestrel/telemetry/mcap_writer.hpp"

namespace kestrel::telemetry {

class McapRecorder : public MessageSink {
 public:
  /// `nice`: the encoding thread's nice increment (see AsyncObserver).
  McapRecorder(const std::string& path, McapCompression compression, size_t chunk_size, EncoderOptions enc,
               int nice = 0);
  ~McapRecorder() override;  ///< finishes the queue and writes the summary and footer
  FlightObserver& observer() { return *async_; }
  void publish(const std::string& topic, uint64_t log_time_ns, std::string payload) override;

 private:
  McapWriter writer_;
  std::map<std::string, uint16_t> ids_;
  std::unique_ptr<FlightEncoder> encoder_;
  std::unique_ptr<AsyncObserver> async_;
};

}  // namespace kestrel::telemetry
