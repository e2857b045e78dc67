// scans.bin (docs/flight-recording.md) read back one record at a time. A
// record's point count is checked against what is left of the file before
// anything is allocated: a corrupt or hostile count (up to 4 G points, 48 GB)
// is a torn record like a crash's, not an allocation.
#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "kestrel/recorder.hpp"

namespace kestrel {
namespace {
constexpr size_t kHeadBytes = 36, kPointBytes = 12;
}  // namespace

ScanRecordReader::ScanRecordReader(const std::string& path)
    : path_(path), f_(std::fopen(path.c_str(), "rb"), &std::fclose) {
  if (!f_) throw std::runtime_error("cannot open scan recording '" + path + "'");
  struct stat st {};
  if (fstat(fileno(f_.get()), &st) != 0 || !S_ISREG(st.st_mode))
    throw std::runtime_error("scan recording '" + path + "' is not a regular file");
  size_ = static_cast<uint64_t>(st.st_size);
}

bool ScanRecordReader::next(Scan* s) {
  FILE* f = f_.get();
  const long offset = std::ftell(f);
  char head[kHeadBytes];
  if (std::fread(head, 1, sizeof(head), f) < sizeof(head)) return false;  // the end, or torn by a crash
  if (std::memcmp(head, "KSCN", 4) != 0)
    throw std::runtime_error(path_ + ": corrupt scan record at byte " + std::to_string(offset) + " (bad magic)");
  uint32_t version, count;
  std::memcpy(&version, head + 4, 4);
  std::memcpy(&count, head + 32, 4);
  if (version != 1)
    throw std::runtime_error(path_ + ": unsupported scan record version " + std::to_string(version) + " at byte " +
                             std::to_string(offset));
  const uint64_t left = size_ - std::min<uint64_t>(size_, static_cast<uint64_t>(offset) + kHeadBytes);
  if (static_cast<uint64_t>(count) * kPointBytes > left) return false;  // torn: fewer bytes than points
  std::vector<unsigned char> buf(static_cast<size_t>(count) * kPointBytes);
  if (std::fread(buf.data(), 1, buf.size(), f) != buf.size()) return false;  // the file shrank
  std::memcpy(&s->seq, head + 8, 8);
  std::memcpy(&s->stamp, head + 16, 8);
  std::memcpy(&s->period, head + 24, 8);
  s->points.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    const unsigned char* p = buf.data() + static_cast<size_t>(i) * kPointBytes;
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

std::vector<Scan> read_scans(const std::string& path) {
  ScanRecordReader reader(path);
  std::vector<Scan> out;
  for (Scan s; reader.next(&s);) out.push_back(std::move(s));
  return out;
}

}  // namespace kestrel
