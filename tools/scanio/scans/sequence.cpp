#include "sequence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "pose_file.hpp"

namespace kestrel::scanio {

namespace fs = std::filesystem;

namespace {
SequenceMeta read_meta(const std::string& file, std::optional<ScanFormat>* format) {
  SequenceMeta m;
  std::ifstream in(file);
  if (!in) return m;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("format")) *format = parse_format(j.at("format").get<std::string>());
    m.period = j.value("scan_period", m.period);
    if (j.contains("bin_layout")) m.bin_layout = parse_bin_layout(j.at("bin_layout").get<std::string>());
    if (j.contains("lidar_extrinsic")) {
      const auto& e = j.at("lidar_extrinsic");
      if (!e.is_array() || e.size() != 7) throw std::invalid_argument("lidar_extrinsic must be [x, y, z, qw, qx, qy, qz]");
      Pose p;
      p.position = Vec3(e[0], e[1], e[2]);
      p.orientation = Quat(e[3], e[4], e[5], e[6]).normalized();
      m.lidar_extrinsic = p.iso();
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("'" + file + "': " + e.what());
  }
  if (!(m.period > 0.0) || !std::isfinite(m.period))
    throw std::runtime_error("'" + file + "': scan_period must be > 0");
  return m;
}
}  // namespace

ScanSequence::ScanSequence(const std::string& dir, std::optional<double> period) : dir_(dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("scan folder '" + dir + "' does not exist or is not a folder");
  std::optional<ScanFormat> declared;
  meta_ = read_meta(dir + "/sequence.json", &declared);
  if (period) {
    if (!(*period > 0.0)) throw std::invalid_argument("scan period must be > 0");
    meta_.period = *period;
  }
  std::vector<std::string> by_format[3];
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string p = e.path().string();
    if (const auto f = format_of_path(p)) by_format[static_cast<int>(*f)].push_back(p);
  }
  int kinds = 0;
  for (int f = 0; f < 3; ++f)
    if (!by_format[f].empty()) {
      ++kinds;
      format_ = static_cast<ScanFormat>(f);
    }
  if (declared) format_ = *declared;
  else if (kinds > 1)
    throw std::runtime_error("scan folder '" + dir +
                             "' mixes scan formats (.pcd, .ply, .bin); keep one, or name it in sequence.json");
  files_ = by_format[static_cast<int>(format_)];
  if (files_.empty()) throw std::runtime_error("scan folder '" + dir + "' has no ." + to_string(format_) + " scan files");
  std::sort(files_.begin(), files_.end());
  const std::string times = dir + "/times.txt";
  if (std::ifstream(times)) {
    times_ = odom::read_times(times);
    if (times_.size() != files_.size())
      throw std::runtime_error("'" + times + "' has " + std::to_string(times_.size()) + " stamps but '" + dir +
                               "' has " + std::to_string(files_.size()) + " scan files: mismatched counts");
  }
}

Scan ScanSequence::read(size_t i) const {
  ReadOptions opt;
  opt.period = meta_.period;
  opt.bin_layout = meta_.bin_layout;
  std::optional<double> stamp;
  if (!times_.empty()) stamp = times_.at(i);
  return read_scan(files_.at(i), opt, stamp, i, static_cast<double>(i) * meta_.period);
}

SequenceWriter::SequenceWriter(const std::string& dir, ScanFormat format, const SequenceMeta& meta)
    : dir_(dir), format_(format), meta_(meta) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw std::runtime_error("cannot create folder '" + dir + "': " + ec.message());
}

std::string SequenceWriter::write(const Scan& scan, const std::string& name) {
  std::string file = name;
  if (file.empty()) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%06zu.%s", stamps_.size(), to_string(format_));
    file = buf;
  }
  const std::string path = dir_ + "/" + file;
  write_scan(path, scan, meta_.bin_layout);
  stamps_.push_back(scan.stamp);
  return path;
}

void SequenceWriter::finish() const {
  {
    std::ofstream t(dir_ + "/times.txt");
    t << std::setprecision(9) << std::fixed;
    for (double s : stamps_) t << s << '\n';
    if (!t) throw std::runtime_error("cannot write '" + dir_ + "/times.txt'");
  }
  const Pose e = Pose::from_iso(meta_.lidar_extrinsic);
  nlohmann::json j;
  j["format"] = to_string(format_);
  j["scan_period"] = meta_.period;
  j["bin_layout"] = to_string(meta_.bin_layout);
  j["lidar_extrinsic"] = {e.position.x(),    e.position.y(),    e.position.z(),   e.orientation.w(),
                          e.orientation.x(), e.orientation.y(), e.orientation.z()};
  std::ofstream m(dir_ + "/sequence.json");
  m << j.dump(2) << '\n';
  if (!m) throw std::runtime_error("cannot write '" + dir_ + "/sequence.json'");
}

}  // namespace kestrel::scanio
