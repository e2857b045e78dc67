#include "degeneracy.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <sstream>

namespace kestrel::odom {

namespace {
/// Marginal information of one 3x3 block: the Schur complement of the other.
Mat3 marginal(const Mat6& H, int block) {
  const int b = block == 0 ? 0 : 3, o = block == 0 ? 3 : 0;
  const Mat3 Hoo = H.block<3, 3>(o, o) + Mat3::Identity() * 1e-9;
  return H.block<3, 3>(b, b) - H.block<3, 3>(b, o) * Hoo.ldlt().solve(H.block<3, 3>(o, b));
}
}  // namespace

DegeneracyReport check_degeneracy(const Mat6& H, double ratio) {
  DegeneracyReport r;
  std::ostringstream note;
  note.precision(2);
  const char* names[2] = {"translation", "rotation"};
  for (int b = 0; b < 2; ++b) {
    Eigen::SelfAdjointEigenSolver<Mat3> es(marginal(H, b));
    const Vec3 ev = es.eigenvalues();  // ascending
    const double q = ev(2) > 0.0 ? std::max(0.0, ev(0)) / ev(2) : 0.0;
    (b == 0 ? r.translation_ratio : r.rotation_ratio) = q;
    // The data's own standard deviation along the weakest direction.
    const double sd = 1.0 / std::sqrt(std::max(ev(0), 1e-300));
    if (b == 0) r.translation_sigma = sd;
    if (q < ratio) {
      r.degenerate = true;
      const Vec3 d = es.eigenvectors().col(0);
      note << names[b] << " weakly constrained along (" << d.x() << ", " << d.y() << ", " << d.z()
           << "), eigenvalue ratio " << q << (b == 0 ? ", sd " : ", sd (rad) ") << sd << "; ";
    }
  }
  r.note = note.str();
  return r;
}

Mat6 covariance_from_information(const Mat6& information) {
  Mat6 H = information;
  H.diagonal().array() += 1e-6;
  return H.ldlt().solve(Mat6::Identity());
}

}  // namespace kestrel::odom
