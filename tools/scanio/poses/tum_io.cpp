#include "tum_io.hpp"

#include "text_table.hpp"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace kestrel::odom {

std::vector<StampedPose> read_tum(const std::string& path) {
  std::vector<StampedPose> out;
  read_table(path, "TUM file", 8, "8 numbers 't x y z qx qy qz qw'", [&](const TableRow& r) {
    const std::vector<double>& v = r.values;
    StampedPose sp;
    sp.t = v[0];
    sp.pose.position = Vec3(v[1], v[2], v[3]);
    Quat q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-6) throw std::invalid_argument(r.where + "zero quaternion");
    sp.pose.orientation = q.normalized();
    if (!out.empty() && sp.t <= out.back().t) throw std::invalid_argument(r.where + "time stamps must increase");
    out.push_back(sp);
  });
  return out;
}

void write_tum(const std::string& path, const std::vector<StampedPose>& poses) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write TUM file '" + path + "'");
  out << std::setprecision(9) << std::fixed;
  for (const auto& sp : poses) {
    const Quat q = sp.pose.orientation.normalized();
    out << sp.t << ' ' << sp.pose.position.x() << ' ' << sp.pose.position.y() << ' ' << sp.pose.position.z() << ' '
        << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  }
  if (!out) throw std::runtime_error("error writing TUM file '" + path + "'");
}

}  // namespace kestrel::odom
