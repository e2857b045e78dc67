#include "kitti_io.hpp"

#include "text_table.hpp"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace kestrel::odom {

std::vector<Pose> read_kitti(const std::string& path) {
  std::vector<Pose> out;
  read_table(path, "KITTI pose file", 12, "12 numbers (3x4 matrix, row-major)", [&](const TableRow& r) {
    const std::vector<double>& v = r.values;
    Mat3 R;
    R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
    // Written with a few decimals a rotation is orthonormal to ~1e-6; anything
    // far off is a file of some other kind, not a rounding error.
    if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-3 || R.determinant() < 0.5)
      throw std::invalid_argument(r.where + "the 3x3 block is not a rotation matrix");
    Pose p;
    p.position = Vec3(v[3], v[7], v[11]);
    p.orientation = Quat(R).normalized();
    out.push_back(p);
  });
  return out;
}

void write_kitti(const std::string& path, const std::vector<Pose>& poses) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write KITTI pose file '" + path + "'");
  out << std::setprecision(9) << std::fixed;
  for (const Pose& p : poses) {
    const Mat3 R = p.orientation.normalized().toRotationMatrix();
    for (int r = 0; r < 3; ++r)
      out << R(r, 0) << ' ' << R(r, 1) << ' ' << R(r, 2) << ' ' << p.position[r] << (r < 2 ? ' ' : '\n');
  }
  if (!out) throw std::runtime_error("error writing KITTI pose file '" + path + "'");
}

}  // namespace kestrel::odom
