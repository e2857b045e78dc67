#include "kestrel/telemetry/mcap_recorder.hpp"

#include "kestrel/telemetry/channels.hpp"

namespace kestrel::telemetry {

McapRecorder::McapRecorder(const std::string& path, McapCompression compression, size_t chunk_size, EncoderOptions enc,
                           int nice)
    : writer_(path, compression, chunk_size) {
  for (const ChannelSpec& c : kestrel_channels()) ids_[c.topic] = writer_.add_json_channel(c.topic, c.schema_name, c.schema);
  encoder_ = std::make_unique<FlightEncoder>(*this, enc);
  async_ = std::make_unique<AsyncObserver>(*encoder_, 0, nice);
}

McapRecorder::~McapRecorder() {
  async_.reset();
  writer_.close();
}

void McapRecorder::publish(const std::string& topic, uint64_t log_time_ns, std::string payload) {
  auto it = ids_.find(topic);
  if (it != ids_.end()) writer_.write(it->second, log_time_ns, payload);
}

}  // namespace kestrel::telemetry
