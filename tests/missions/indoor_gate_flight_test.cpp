// The paper's indoor experiment (ICUAS 2021, Sec. 4-C, Figs. 9-10) as a test:
// configs/indoor_gate.yaml, the README's default mission, is flown through the
// executive with the paper's pipeline (MARS, voxel window, EKF, lattice,
// waypoint sampler, time-optimal control), and the recording is held to what
// the paper shows: the person stepping into the doorway is marked in the map,
// the 1 Hz replan changes the plan around them while the committed part of the
// trajectory is kept (no emergency stop by the guard), the vehicle keeps the
// planner's distance from them, and their cells are cleared once they leave.
#include <gtest/gtest.h>

#include <set>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "mission_flight.hpp"

using namespace kestrel;
using kestrel::mission_test::vec;

namespace {

// The person of configs/worlds/indoor_gate.yaml: a cylinder standing in the
// doorway, foot centre (0, 10, 0), from `arrives` until `leaves`.
constexpr double kPersonX = 0.0, kPersonY = 10.0, kRadius = 0.3, kHeight = 1.8;
constexpr double kArrives = 5.34, kLeaves = 19.0;
constexpr double kDMin = 1.0;  // the lattice planner's safety distance (paper 3.E)

double distance_to_person(const Vec3& p) {
  const double dh = std::max(0.0, std::hypot(p.x() - kPersonX, p.y() - kPersonY) - kRadius);
  const double dv = std::max(0.0, p.z() - kHeight);
  return std::hypot(dh, dv);
}

/// Occupied voxel centres where the person stands (not the floor, not the lintel).
size_t cells_at_person(const Json& centres) {
  size_t n = 0;
  for (const Json& c : centres) {
    const double x = c[0], y = c[1], z = c[2];
    if (std::hypot(x - kPersonX, y - kPersonY) < 0.45 && z > 0.4 && z < 1.7) ++n;
  }
  return n;
}

struct Plan {
  double t, start_time;
  bool splice;
  double min_person_distance;  ///< of the planned path through the gate (|x| < 3 m)
};

struct Recording {
  std::vector<Plan> plans;
  std::vector<std::pair<double, size_t>> maps;  ///< time, occupied cells at the person
  std::vector<std::pair<double, Vec3>> truth;
  mission_test::Flown flown;
};

const Recording& indoor_gate_flight() {
  static const Recording rec = [] {
    Recording r;
    r.flown = mission_test::fly("configs/indoor_gate.yaml", [&r](const Json& j) {
      const std::string ch = j["ch"];
      if (ch == "truth") {
        r.truth.emplace_back(j["t"].get<double>(), vec(j["p"]));
      } else if (ch == "map") {
        r.maps.emplace_back(j["t"].get<double>(), cells_at_person(j["centres"]));
      } else if (ch == "plan" && j["status"] == "exact_solution") {
        double d = INFINITY;
        for (const Json& q : j["points"])
          if (std::abs(q[0].get<double>()) < 3.0) d = std::min(d, distance_to_person(vec(q)));
        r.plans.push_back({j["t"], j["start_time"], j["splice"], d});
      }
    });
    return r;
  }();
  return rec;
}

/// When the vehicle's true position first crosses the gate (x = 0).
double gate_crossing(const Recording& r) {
  for (const auto& [t, p] : r.truth)
    if (p.x() > 0.0) return t;
  return INFINITY;
}

}  // namespace

TEST(IndoorGateFlight, MissionSucceedsWithoutCollisionAndWithinTheTrackingTunnel) {
  const Recording& r = indoor_gate_flight();
  EXPECT_TRUE(r.flown.success) << r.flown.failure;
  EXPECT_EQ(r.flown.summary["collisions"], 0);
  EXPECT_LT(r.flown.summary["max_tracking_error_m"].get<double>(), 1.0);
  EXPECT_TRUE(r.flown.summary["failsafes"].empty()) << r.flown.summary["failsafes"].dump();
}

// issue 24: every key of the paper pipeline's config, the framework's and
// each plugin's, is read by some code path of the flight: none is validated
// and documented but ignored (as supervisor.max_tracking_error and
// rates.scan were).
TEST(IndoorGateFlight, EveryConfigKeyIsRead) {
  const Recording& r = indoor_gate_flight();
  // The MCAP log is written by the kestrel tool around run_pipeline
  // (tools/kestrel/run_telemetry.cpp), which this test calls directly; the
  // report test (check_report.cmake) runs the tool and reads the MCAP.
  const std::set<std::string> read_by_the_tool = {"recorder.mcap", "recorder.mcap_compression", "recorder.mcap_chunk_kb"};
  std::string list;
  for (const std::string& k : r.flown.unread)
    if (!read_by_the_tool.count(k)) list += k + " ";
  EXPECT_TRUE(list.empty()) << "never read: " << list;
}

TEST(IndoorGateFlight, TheMapMarksThePersonAndClearsTheCellsAfterTheyLeave) {
  const Recording& r = indoor_gate_flight();
  size_t most_while_standing = 0;
  int maps_after = 0;
  for (const auto& [t, n] : r.maps) {
    if (t > kArrives + 1.0 && t < kLeaves) most_while_standing = std::max(most_while_standing, n);
    // Gone from the doorway 0.5 s after leaving; the 30-scan window forgets in 3 s.
    if (t > kLeaves + 0.5 + 3.0) {
      ++maps_after;
      EXPECT_EQ(n, 0u) << "stale person cells in the map of t = " << t;
    }
  }
  EXPECT_GE(most_while_standing, 10u) << "the person in the doorway is not in the map";
  EXPECT_GE(maps_after, 3);
}

TEST(IndoorGateFlight, TheReplanGoesAroundThePersonKeepingTheCommittedPart) {
  const Recording& r = indoor_gate_flight();
  EXPECT_EQ(r.flown.summary["guard_stops"], 0) << "the guard had to brake: the 1 Hz replan came too late";
  const double crossing = gate_crossing(r);
  ASSERT_LT(crossing, kLeaves) << "the vehicle passed the gate after the person left";
  // The plan that changed: made while the person stood there and before the
  // gate, the first to move the path away from them where the plan before
  // went through them. With the realistic sensor the person fills in over a
  // few sweeps, so the path may clear d_min only a plan or two later.
  std::optional<Plan> changed;
  bool cleared = false;
  for (size_t i = 1; i < r.plans.size(); ++i) {
    const Plan& p = r.plans[i];
    if (p.t < kArrives || p.t > crossing) continue;
    if (!changed && r.plans[i - 1].min_person_distance < kRadius && p.min_person_distance > kRadius + 0.3) changed = p;
    if (changed && p.min_person_distance >= kDMin - 0.05) cleared = true;
  }
  ASSERT_TRUE(changed) << "no replan moved the path away from the person in the doorway";
  EXPECT_TRUE(cleared) << "no plan before the gate cleared the person by d_min";
  EXPECT_TRUE(changed->splice) << "the plan around the person started from rest, not from the committed trajectory";
  EXPECT_GT(changed->start_time, changed->t + 0.5) << "the committed part ahead of the waypoint was not kept";
  // And the vehicle flew it: through the gate, clear of the person by d_min
  // less the tracking error the tunnel allows for.
  double closest = INFINITY;
  for (const auto& [t, p] : r.truth)
    if (t > kArrives && t < kLeaves) closest = std::min(closest, distance_to_person(p));
  EXPECT_GT(closest, kDMin - 0.1);
}
