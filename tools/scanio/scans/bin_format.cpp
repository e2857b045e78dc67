// KITTI-style .bin scans: little-endian float32 records, no header.
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "scan_file.hpp"

namespace kestrel::scanio {

namespace {
using File = std::unique_ptr<FILE, int (*)(FILE*)>;
size_t floats_per_point(BinLayout l) { return l == BinLayout::Xyzi ? 4 : 5; }
}  // namespace

CloudFile read_bin_cloud(const std::string& path, BinLayout layout) {
  File f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw std::runtime_error("scan file '" + path + "' cannot be opened");
  std::fseek(f.get(), 0, SEEK_END);
  const long bytes = std::ftell(f.get());
  std::fseek(f.get(), 0, SEEK_SET);
  const size_t stride = floats_per_point(layout) * sizeof(float);
  if (bytes < 0 || static_cast<size_t>(bytes) % stride != 0)
    throw std::runtime_error("scan file '" + path + "': " + std::to_string(bytes) + " bytes is not a multiple of " +
                             std::to_string(stride) + " (layout " + to_string(layout) + ")");
  std::vector<float> v(static_cast<size_t>(bytes) / sizeof(float));
  if (std::fread(v.data(), 1, static_cast<size_t>(bytes), f.get()) != static_cast<size_t>(bytes))
    throw std::runtime_error("scan file '" + path + "': read error");
  const size_t n = floats_per_point(layout), count = v.size() / n;
  CloudFile c;
  c.points.resize(count);
  if (layout == BinLayout::Xyzit) {
    c.time.resize(count);
    c.time_field = "time";
  }
  for (size_t i = 0; i < count; ++i) {
    const float* r = v.data() + i * n;
    LidarPoint& p = c.points[i];
    p.x = r[0];
    p.y = r[1];
    p.z = r[2];
    p.intensity = r[3];
    if (layout == BinLayout::Xyzit) c.time[i] = r[4];
  }
  return c;
}

void write_bin_cloud(const std::string& path, const Scan& scan, BinLayout layout) {
  const size_t n = floats_per_point(layout);
  std::vector<float> v(scan.points.size() * n);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const LidarPoint& p = scan.points[i];
    float* r = v.data() + i * n;
    r[0] = p.x;
    r[1] = p.y;
    r[2] = p.z;
    r[3] = p.intensity;
    if (layout == BinLayout::Xyzit) r[4] = p.time;
  }
  File f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) throw std::runtime_error("cannot write scan file '" + path + "'");
  if (std::fwrite(v.data(), sizeof(float), v.size(), f.get()) != v.size())
    throw std::runtime_error("error writing scan file '" + path + "'");
}

}  // namespace kestrel::scanio
