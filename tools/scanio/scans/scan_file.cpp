#include "scan_file.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kestrel::scanio {

ScanFormat parse_format(const std::string& name) {
  if (name == "pcd") return ScanFormat::Pcd;
  if (name == "ply") return ScanFormat::Ply;
  if (name == "bin") return ScanFormat::Bin;
  throw std::invalid_argument("unknown scan format '" + name + "' (pcd, ply or bin)");
}

const char* to_string(ScanFormat f) {
  switch (f) {
    case ScanFormat::Pcd: return "pcd";
    case ScanFormat::Ply: return "ply";
    case ScanFormat::Bin: return "bin";
  }
  return "?";
}

std::optional<ScanFormat> format_of_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return std::nullopt;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == "pcd" || ext == "ply" || ext == "bin") return parse_format(ext);
  return std::nullopt;
}

BinLayout parse_bin_layout(const std::string& name) {
  if (name == "xyzi") return BinLayout::Xyzi;
  if (name == "xyzit") return BinLayout::Xyzit;
  throw std::invalid_argument("unknown .bin layout '" + name + "' (xyzi or xyzit)");
}

const char* to_string(BinLayout l) { return l == BinLayout::Xyzi ? "xyzi" : "xyzit"; }

namespace {
// Stamps above this are absolute (epoch or simulated clock), not offsets into a sweep.
constexpr double kAbsoluteTime = 1e3;

// Drops non-finite points (organised clouds mark missing returns with NaN).
void drop_invalid(CloudFile* c) {
  size_t k = 0;
  for (size_t i = 0; i < c->points.size(); ++i) {
    const LidarPoint& p = c->points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (!c->time.empty()) {
      if (!std::isfinite(c->time[i])) continue;
      c->time[k] = c->time[i];
    }
    c->points[k++] = p;
  }
  c->points.resize(k);
  if (!c->time.empty()) c->time.resize(k);
}

// Without time stamps a spinning sensor's points are timed by their azimuth.
void time_by_azimuth(Scan* s) {
  const LidarPoint& p0 = s->points.front();
  const double az0 = std::atan2(p0.y, p0.x);
  for (LidarPoint& p : s->points) {
    double d = std::atan2(p.y, p.x) - az0;
    d -= 2.0 * M_PI * std::floor(d / (2.0 * M_PI));
    p.time = static_cast<float>(s->period * d / (2.0 * M_PI));
  }
}
}  // namespace

Scan read_scan(const std::string& path, const ReadOptions& opt, std::optional<double> stamp, uint64_t seq,
               double default_stamp) {
  const std::optional<ScanFormat> fmt = format_of_path(path);
  if (!fmt) throw std::runtime_error("scan file '" + path + "': unknown extension (expected .pcd, .ply or .bin)");
  if (!(opt.period > 0.0)) throw std::invalid_argument("scan period must be > 0");
  CloudFile c = *fmt == ScanFormat::Bin   ? read_bin_cloud(path, opt.bin_layout)
                : *fmt == ScanFormat::Pcd ? read_pcd_cloud(path)
                                          : read_ply_cloud(path);
  drop_invalid(&c);
  if (c.points.empty()) throw std::runtime_error("scan file '" + path + "': no valid points");

  Scan s;
  s.seq = seq;
  s.period = opt.period;
  s.points = std::move(c.points);
  if (c.time.empty()) {
    s.stamp = stamp.value_or(default_stamp);
    if (opt.azimuth_times) time_by_azimuth(&s);
    return s;
  }
  const double tmin = *std::min_element(c.time.begin(), c.time.end());
  const bool absolute = tmin > kAbsoluteTime;
  s.stamp = stamp ? *stamp : (absolute ? tmin : default_stamp);
  const double base = absolute ? s.stamp : 0.0;
  for (size_t i = 0; i < s.points.size(); ++i) {
    const double rel = c.time[i] - base;
    // A little slack: stamps and times are rounded independently when written.
    if (rel < -1e-4 || rel > 1.5 * s.period) {
      std::ostringstream os;
      os.precision(9);
      os << "scan file '" << path << "': point " << i << " has " << c.time_field << " = " << c.time[i]
         << ", i.e. " << rel << " s into a sweep of " << s.period
         << " s (scan period or time unit wrong, or times.txt does not match the files?)";
      throw std::runtime_error(os.str());
    }
    s.points[i].time = static_cast<float>(std::max(0.0, rel));
  }
  return s;
}

void write_scan(const std::string& path, const Scan& scan, BinLayout bin_layout) {
  const std::optional<ScanFormat> fmt = format_of_path(path);
  if (!fmt) throw std::runtime_error("scan file '" + path + "': unknown extension (expected .pcd, .ply or .bin)");
  if (*fmt == ScanFormat::Bin)
    write_bin_cloud(path, scan, bin_layout);
  else
    write_pcl_cloud(path, scan, *fmt);
}

void write_points(const std::string& path, const std::vector<Vec3f>& points) {
  const std::optional<ScanFormat> fmt = format_of_path(path);
  if (!fmt || *fmt == ScanFormat::Bin)
    throw std::runtime_error("point file '" + path + "': unknown extension (expected .pcd or .ply)");
  write_pcl_points(path, points, *fmt);
}

}  // namespace kestrel::scanio
