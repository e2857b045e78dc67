// The indoor_gate mission under a flight controller's 2 deg attitude error
// (configs/variants/indoor_gate_fc_attitude.yaml, issue 29): it succeeds
// without a collision and the estimate's velocity stays within 0.05 m/s RMS
// of the truth. The paper's EKF, which takes that attitude as the truth, gave
// 0.16 m/s and collided on the same flight.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mission_flight.hpp"

using namespace kestrel;
using kestrel::mission_test::vec;

namespace {

struct Recording {
  std::vector<std::pair<double, Vec3>> estimate, truth;  // velocity by time
  mission_test::Flown flown;
};

const Recording& flight() {
  static const Recording rec = [] {
    Recording r;
    r.flown = mission_test::fly("configs/variants/indoor_gate_fc_attitude.yaml", [&r](const Json& j) {
      const std::string ch = j.value("ch", "");
      if (ch == "state" && j.value("valid", false)) r.estimate.emplace_back(j["t"].get<double>(), vec(j["v"]));
      if (ch == "truth") r.truth.emplace_back(j["t"].get<double>(), vec(j["v"]));
    });
    return r;
  }();
  return rec;
}

TEST(AttitudeErrorFlight, TheMissionSucceedsWithoutCollision) {
  const auto& r = flight();
  EXPECT_TRUE(r.flown.success) << r.flown.failure;
  EXPECT_EQ(r.flown.summary["collisions"].get<int>(), 0);
}

TEST(AttitudeErrorFlight, VelocityWithinFiveCentimetresPerSecondRms) {
  const auto& r = flight();
  // State and truth are recorded at the same 50 Hz instants: pair them by time.
  double sum = 0.0;
  long n = 0;
  size_t j = 0;
  for (const auto& [t, v] : r.estimate) {
    while (j < r.truth.size() && r.truth[j].first < t - 1e-9) ++j;
    if (j == r.truth.size()) break;
    if (std::abs(r.truth[j].first - t) > 1e-9) continue;
    sum += (v - r.truth[j].second).squaredNorm();
    ++n;
  }
  ASSERT_GT(n, 1000);
  const double rmse = std::sqrt(sum / static_cast<double>(n));
  std::printf("indoor_gate at 2 deg attitude error: velocity RMSE %.4f m/s over %ld states\n", rmse, n);
  EXPECT_LE(rmse, 0.05);
}

}  // namespace
