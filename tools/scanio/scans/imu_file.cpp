#include "imu_file.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "text_table.hpp"

namespace kestrel::scanio {

std::vector<ImuSample> read_imu_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("IMU file '" + path + "': cannot be read");
  std::vector<ImuSample> out;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const std::string where = "IMU file '" + path + "', line " + std::to_string(line_no);
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> v;
    try {
      v = odom::parse_numbers(line, where + ": ");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    if (v.size() != 7 && v.size() != 11)
      throw std::runtime_error(where + ": expected 7 numbers (t gx gy gz ax ay az) or 11 (with qx qy qz qw), got " +
                               std::to_string(v.size()));
    ImuSample s;
    s.t = v[0];
    s.angular_velocity = Vec3(v[1], v[2], v[3]);
    s.specific_force = Vec3(v[4], v[5], v[6]);
    s.has_orientation = v.size() == 11;
    if (s.has_orientation) {
      const Quat q(v[10], v[7], v[8], v[9]);
      if (!(q.norm() > 1e-6)) throw std::runtime_error(where + ": the attitude quaternion is zero");
      s.orientation = q.normalized();
    }
    if (!out.empty() && s.t < out.back().t)
      throw std::runtime_error(where + ": time " + std::to_string(s.t) + " is before the previous sample's " +
                               std::to_string(out.back().t));
    out.push_back(s);
  }
  if (out.empty()) throw std::runtime_error("IMU file '" + path + "': no samples");
  return out;
}

void write_imu_file(const std::string& path, const std::vector<ImuSample>& samples) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("IMU file '" + path + "': cannot be written");
  out << "# t gx gy gz ax ay az [qx qy qz qw]\n";
  out.precision(9);
  for (const ImuSample& s : samples) {
    out << std::fixed << s.t << ' ' << s.angular_velocity.x() << ' ' << s.angular_velocity.y() << ' '
        << s.angular_velocity.z() << ' ' << s.specific_force.x() << ' ' << s.specific_force.y() << ' '
        << s.specific_force.z();
    if (s.has_orientation)
      out << ' ' << s.orientation.x() << ' ' << s.orientation.y() << ' ' << s.orientation.z() << ' '
          << s.orientation.w();
    out << '\n';
  }
  if (!out) throw std::runtime_error("IMU file '" + path + "': write failed");
}

}  // namespace kestrel::scanio
