#include "recording_stream.hpp"

#include <cstring>
#include <stdexcept>
#include <vector>

#include "kestrel/recorder.hpp"

namespace kestrel::scanio {

RecordingScanReader::RecordingScanReader(const std::string& path)
    : path_(path), f_(std::fopen(path.c_str(), "rb"), &std::fclose) {
  if (!f_) throw std::runtime_error("cannot open scan recording '" + path + "'");
}

bool RecordingScanReader::next(Scan* s) {
  FILE* f = f_.get();
  const long offset = std::ftell(f);
  char head[36];
  if (std::fread(head, 1, sizeof(head), f) < sizeof(head)) return false;
  if (std::memcmp(head, "KSCN", 4) != 0)
    throw std::runtime_error(path_ + ": corrupt scan record at byte " + std::to_string(offset) + " (bad magic)");
  uint32_t version, count;
  std::memcpy(&version, head + 4, 4);
  std::memcpy(&s->seq, head + 8, 8);
  std::memcpy(&s->stamp, head + 16, 8);
  std::memcpy(&s->period, head + 24, 8);
  std::memcpy(&count, head + 32, 4);
  if (version != 1)
    throw std::runtime_error(path_ + ": unsupported scan record version " + std::to_string(version) + " at byte " +
                             std::to_string(offset));
  std::vector<unsigned char> buf(static_cast<size_t>(count) * 12);
  if (std::fread(buf.data(), 1, buf.size(), f) != buf.size()) return false;
  s->points.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    const unsigned char* p = buf.data() + static_cast<size_t>(i) * 12;
    int16_t xyz[3];
    uint16_t t, col;
    std::memcpy(xyz, p, 6);
    std::memcpy(&t, p + 6, 2);
    std::memcpy(&col, p + 10, 2);
    LidarPoint& lp = s->points[i];
    lp.x = static_cast<float>(xyz[0] * kScanPosUnit);
    lp.y = static_cast<float>(xyz[1] * kScanPosUnit);
    lp.z = static_cast<float>(xyz[2] * kScanPosUnit);
    lp.time = static_cast<float>(t * kScanTimeUnit);
    lp.intensity = p[8];
    lp.ring = p[9];
    lp.column = col;
  }
  return true;
}

}  // namespace kestrel::scanio
