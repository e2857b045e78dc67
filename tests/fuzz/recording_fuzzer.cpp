// A flight recording as the replay hardware plugin loads it
// (plugins/hardware/replay/recording_reader.cpp): flight.jsonl, then after
// the part separator scans.bin (read by the framework's ScanRecordReader,
// which the offline tools stream with too).
#include <filesystem>

#include "fuzz_input.hpp"
#include "recording_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string_view> parts = kestrel::fuzz::split_parts(data, size);
  const std::string dir = kestrel::fuzz::scratch_dir() + "/recording";
  std::filesystem::create_directories(dir);
  kestrel::fuzz::write_scratch("recording/flight.jsonl", parts[0]);
  // Without a second part there is no scans.bin, which is an error of its own.
  const std::string scans = dir + "/scans.bin";
  if (parts.size() > 1) kestrel::fuzz::write_scratch("recording/scans.bin", parts[1]);
  else std::filesystem::remove(scans);
  try {
    kestrel::replay::load_recording(dir);
  } catch (const std::runtime_error& e) {
    kestrel::fuzz::require_clear(e, dir);
  }
  return 0;
}
