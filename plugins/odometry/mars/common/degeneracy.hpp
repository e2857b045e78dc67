#pragma once
// Degeneracy from a registration's information matrix (6x6, order
// [position, rotation]): the marginal information of translation and of
// rotation are each eigen-decomposed; a direction whose eigenvalue is below
// `ratio` times the block's largest is poorly constrained (a corridor's axis,
// an open field's horizontal plane and yaw).
#include <string>

#include "kestrel/types.hpp"

namespace kestrel::odom {

struct DegeneracyReport {
  bool degenerate = false;
  std::string note;              ///< which block, which direction, the ratio
  double translation_ratio = 1;  ///< min/max eigenvalue of the marginal translation information
  double rotation_ratio = 1;
  /// m, the data's standard deviation along the weakest translation
  /// direction. Only a figure for the log: in a tunnel's first metres it
  /// read 3 cm while the estimate slid 1.4 m (docs/simulator.md).
  double translation_sigma = 0;
};

DegeneracyReport check_degeneracy(const Mat6& information, double ratio);

/// Covariance of a pose estimate from its information (lightly regularised).
Mat6 covariance_from_information(const Mat6& information);

}  // namespace kestrel::odom
