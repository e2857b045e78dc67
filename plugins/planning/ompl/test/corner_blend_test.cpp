// Flying through the corners (corner_blend.cpp): limits held everywhere, no stop
// at a corner the checks allow, a corner the checks refuse cut down to a stop,
// and the geometric planner through an L-shaped corridor.
#include <gtest/gtest.h>

#include <limits>

#include "kestrel/ompl_planning/ompl_planner.hpp"
#include "support/checks.hpp"
#include "support/worlds.hpp"

using namespace kestrel;
using namespace kestrel::ompl_planning;

namespace {

planning_test::Limits euclidean(double d_min) {
  planning_test::Limits l;  // v_max 1 m/s (Euclidean: the geometric paths bound the speed), a_max 2 m/s^2 per axis
  l.euclidean_v = true;
  l.d_min = d_min;
  return l;
}

// The slowest speed over the samples that `near` selects.
template <class Near>
double slowest(const Trajectory& t, Near near) {
  double v = std::numeric_limits<double>::infinity();
  for (double tt = t.start_time(); tt <= t.end_time(); tt += 0.005) {
    const KinematicState s = t.sample(tt);
    if (near(s.p)) v = std::min(v, s.v.norm());
  }
  return v;
}

// Distance from p to the polyline.
double off_polyline(const std::vector<Vec3>& wp, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < wp.size(); ++i) {
    const Vec3 e = wp[i + 1] - wp[i];
    const double s = std::clamp((p - wp[i]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    d = std::min(d, (wp[i] + s * e - p).norm());
  }
  return d;
}

const auto kAlwaysClear = [](const Vec3&) { return true; };

}  // namespace

TEST(CornerBlend, FliesAnLWithoutStoppingWithinLimits) {
  const std::vector<Vec3> wp{Vec3(0, 0, 1), Vec3(5, 0, 1), Vec3(5, 5, 1)};
  const Trajectory t = corner_blended(wp, Vec3::Zero(), CornerLimits{}, kAlwaysClear, 3.0);
  const auto map = make_empty_obstacle_map();
  EXPECT_EQ(planning_test::check_trajectory(t, euclidean(0.0), *map, &wp.front()), "");
  EXPECT_DOUBLE_EQ(t.start_time(), 3.0);
  EXPECT_LT((t.sample(t.end_time()).p - wp.back()).norm(), 1e-9);
  const double at_corner = slowest(t, [&](const Vec3& p) { return (p - wp[1]).norm() < 1.0; });
  EXPECT_GT(at_corner, 0.3);  // a 90 degree turn at up to 1 m/s: the blend's middle is at 0.71 of it
  // Faster than stopping at the corner (2 x (5 m at 1 m/s + 0.5 s of ramps) = 11 s).
  EXPECT_LT(t.duration(), time_parameterise(wp, 1.0, 2.0, 0.0).duration() - 0.4);
  // The blend cut the corner by no more than max_deviation.
  for (double tt = t.start_time(); tt <= t.end_time(); tt += 0.01)
    EXPECT_LE(off_polyline(wp, t.sample(tt).p), CornerLimits{}.max_deviation + 1e-9);
}

TEST(CornerBlend, SharperTurnsAreSlowerAndManyCornersStayWithinLimits) {
  const std::vector<Vec3> gentle{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(8, 1, 0)};
  const std::vector<Vec3> sharp{Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(1, 1, 0)};
  const CornerLimits lim;
  const Trajectory a = corner_blended(gentle, Vec3::Zero(), lim, kAlwaysClear, 0.0);
  const Trajectory b = corner_blended(sharp, Vec3::Zero(), lim, kAlwaysClear, 0.0);
  const double va = slowest(a, [&](const Vec3& p) { return (p - gentle[1]).norm() < 0.3; });
  const double vb = slowest(b, [&](const Vec3& p) { return (p - sharp[1]).norm() < 0.3; });
  EXPECT_GT(va, 0.9);
  EXPECT_LT(vb, va);
  const std::vector<Vec3> zigzag{Vec3(0, 0, 0), Vec3(3, 0, 0),   Vec3(3, 0.2, 0), Vec3(1, 4, 2),
                                 Vec3(1, 4, 2), Vec3(0.5, 4, 2), Vec3(6, -2, 0)};
  const auto map = make_empty_obstacle_map();
  EXPECT_EQ(planning_test::check_trajectory(corner_blended(zigzag, Vec3::Zero(), lim, kAlwaysClear, 0.0),
                                            euclidean(0.0), *map, &zigzag.front()),
            "");
}

TEST(CornerBlend, MovingStartAndAStartAboveVmax) {
  const auto map = make_empty_obstacle_map();
  for (const Vec3& v0 : {Vec3(0.8, 0.4, 0), Vec3(1.3, 0.65, 0)}) {
    const double brake = v0.squaredNorm() / (2 * 2.0);  // along-track deceleration a_max / |d|_inf = 2 m/s^2
    const Vec3 run = Vec3::Zero() + v0.normalized() * 2 * brake;
    const std::vector<Vec3> wp{Vec3::Zero(), run, run + Vec3(0, 4, 1)};
    const Trajectory t = corner_blended(wp, v0, CornerLimits{}, kAlwaysClear, 0.0);
    const Vec3 p0 = Vec3::Zero();
    EXPECT_EQ(planning_test::check_trajectory(t, euclidean(0.0), *map, &p0, &v0), "") << v0.transpose();
    EXPECT_LT((t.sample(t.end_time()).p - wp.back()).norm(), 1e-9);
  }
  // A start velocity off the first leg (too slow for its run-out to count) brakes in place first.
  const Vec3 p0 = Vec3::Zero(), slow(1e-5, 0, 0);
  const std::vector<Vec3> up{p0, Vec3(0, 3, 0)};
  EXPECT_EQ(planning_test::check_trajectory(corner_blended(up, slow, CornerLimits{}, kAlwaysClear, 0.0), euclidean(0.0),
                                            *map, &p0, &slow),
            "");
}

TEST(CornerBlend, ARefusedCornerIsCutDownToAStop) {
  const std::vector<Vec3> wp{Vec3(0, 0, 1), Vec3(5, 0, 1), Vec3(5, 5, 1)};
  // Only the polyline itself is clear: every blend leaves it, so each is refused.
  const auto on_path = [&](const Vec3& p) { return off_polyline(wp, p) < 1e-9; };
  const Trajectory t = corner_blended(wp, Vec3::Zero(), CornerLimits{}, on_path, 0.0);
  for (double tt = t.start_time(); tt <= t.end_time(); tt += 0.01) ASSERT_TRUE(on_path(t.sample(tt).p)) << tt;
  EXPECT_LT(slowest(t, [&](const Vec3& p) { return (p - wp[1]).norm() < 0.05; }), 0.05);
  // A corridor 2 cm wide still allows a short blend: slower than in free space, but no stop.
  const auto corridor = [&](const Vec3& p) { return off_polyline(wp, p) < 0.02; };
  const Trajectory c = corner_blended(wp, Vec3::Zero(), CornerLimits{}, corridor, 0.0);
  for (double tt = c.start_time(); tt <= c.end_time(); tt += 0.01) ASSERT_TRUE(corridor(c.sample(tt).p)) << tt;
  const double v = slowest(c, [&](const Vec3& p) { return (p - wp[1]).norm() < 0.5; });
  EXPECT_GT(v, 0.1);
  EXPECT_LT(v, slowest(corner_blended(wp, Vec3::Zero(), CornerLimits{}, kAlwaysClear, 0.0),
                       [&](const Vec3& p) { return (p - wp[1]).norm() < 0.5; }));
}

// An L-shaped corridor: a block fills the inside of the L, the geofence closes
// it; from one arm's end to the other's the path turns 90 degrees at the corner.
TEST(CornerBlend, GeometricPlannerFliesTheLCorridorsCorner) {
  planning_test::VoxelWorld w;
  w.add_box(Vec3(3.5, 3.5, -1), Vec3(14, 14, 5));
  const auto map = w.map();
  for (const char* algo : {"rrtconnect", "informed_rrtstar"}) {
    OmplConfig c;
    c.algorithm = parse_algorithm(algo);
    const OmplPlanner p(c);
    OmplRequest r;
    r.map = map.get();
    r.bounds = Box{Vec3(-0.5, -0.5, 0.5), Vec3(12, 12, 2.5)};
    r.start_position = Vec3(10, 1.5, 1.5);
    r.goal = Vec3(1.5, 10, 1.5);
    r.time_budget = 1.0;
    const OmplResult res = p.plan(r);
    ASSERT_EQ(res.status, OmplStatus::Exact) << algo << ": " << res.reason;
    planning_test::Limits l = euclidean(c.d_min);
    l.bounds = r.bounds;
    EXPECT_EQ(planning_test::check_trajectory(res.trajectory, l, *map, &r.start_position), "") << algo;
    const double at_corner =
        slowest(res.trajectory, [](const Vec3& q) { return q.x() < 3.5 && q.y() < 3.5; });
    EXPECT_GT(at_corner, 0.3 * c.v_max) << algo;
    EXPECT_LT((res.trajectory.sample(res.trajectory.end_time()).p - r.goal).norm(), 1e-6);
  }
}
