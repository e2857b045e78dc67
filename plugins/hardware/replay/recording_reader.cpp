#include "recording_reader.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "kestrel/recorder.hpp"
#include "kestrel/recording_meta.hpp"

namespace kestrel::replay {
namespace {
Vec3 v3(const nlohmann::json& j) { return Vec3(j.at(0), j.at(1), j.at(2)); }
Quat q4(const nlohmann::json& j) { return Quat(j.at(0), j.at(1), j.at(2), j.at(3)).normalized(); }
}  // namespace

Recording load_recording(const std::string& dir) {
  Recording r;
  const std::string f = dir + "/flight.jsonl";
  std::ifstream in(f);
  if (!in) throw std::runtime_error("cannot open flight recording '" + f + "'");
  std::string line;
  bool have_meta = false;
  for (int n = 1; std::getline(in, line); ++n) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const std::exception&) {
      if (in.peek() == EOF) break;  // torn last line of a crashed run
      throw std::runtime_error(f + ":" + std::to_string(n) + ": malformed line");
    }
    try {
      const std::string ch = j.at("ch");
      if (ch == "meta") {
        have_meta = true;
        const RecordingMeta m = read_recording_meta(j);
        if (m.lidar_extrinsic) r.lidar_extrinsic = m.lidar_extrinsic->iso();
        if (m.initial_pose) r.initial_pose = *m.initial_pose;
        r.scan_decimation = m.scan_decimation;
      } else if (ch == "imu") {
        ImuSample s;
        s.t = j.at("t");
        s.specific_force = v3(j.at("f"));
        s.angular_velocity = v3(j.at("w"));
        s.orientation = q4(j.at("q"));
        r.imu.push_back(s);
      } else if (ch == "truth" && j.contains("q")) {
        TruthState s;
        s.t = j.at("t");
        s.pose.position = v3(j.at("p"));
        s.pose.orientation = q4(j.at("q"));
        s.velocity = v3(j.at("v"));
        if (j.contains("a")) s.acceleration = v3(j["a"]);
        r.truth.push_back(s);
      }
    } catch (const std::exception& e) {  // a field of this line: nlohmann's or the meta reader's
      throw std::runtime_error(f + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  if (!have_meta) throw std::runtime_error(f + ": no meta record: not a Kestrel flight recording");
  r.scans = read_scans(dir + "/scans.bin");
  return r;
}

}  // namespace kestrel::replay
