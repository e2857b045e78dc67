#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>

#include "flight.hpp"
#include "registration.hpp"

using namespace kestrel;
using namespace kestrel::mars;

namespace {
Iso3 pose(const Vec3& p, double yaw, double roll = 0.0) {
  Iso3 T = Iso3::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  T.translation() = p;
  return T;
}
std::vector<Eigen::Vector3f> to_world(const Scan& s, const Iso3& T) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : s.points) out.push_back((T * Vec3(p.x, p.y, p.z)).cast<float>());
  return out;
}
}  // namespace

namespace {
/// Sweep `moved` registered against the surfel map of sweep `still` from the
/// prediction "not moved", with the pair weight of extended directions `ew`.
struct FromRest {
  RegistrationResult r;
  UniformSpline spline{0.0, 0.1};
  double start = 0, end = 0;  ///< the moved sweep's
};
FromRest register_from_rest(const synth::BoxWorld& world, const Iso3& still, const Iso3& moved, double ew,
                            uint64_t seed, const WeakAxes& weak = {}) {
  synth::LidarSpec spec;
  std::mt19937_64 rng(seed);
  const Scan sa = synth::sweep(world, spec, [&](double) { return still; }, 0.0, 0, &rng);
  const Scan sb = synth::sweep(world, spec, [&](double) { return moved; }, 0.1, 1, &rng);
  MarsConfig cfg;
  cfg.iterations = 10;
  cfg.extent_weight = ew;
  LocalSurfelMap map(cfg.grid, cfg.max_keyframes, cfg.min_surfel_points);
  map.add_keyframe(to_world(sa, still), still.translation());
  ScanSurfelBuilder builder(cfg.grid);
  WindowScan w;
  w.stamp = sb.stamp;
  w.period = sb.period;
  w.surfels = builder.build(sb, cfg.segments, cfg.min_surfel_points);
  index_segments(&w, cfg.segments);
  FromRest out;
  out.spline = UniformSpline(sb.stamp - 0.1, 0.1);
  ControlPoint c;  // initial guess: the first pose
  c.q = Quat(still.rotation());
  c.p = still.translation();
  for (int k = 0; k < 5; ++k) out.spline.push_back(c);
  out.r = register_window(&out.spline, {&w}, map, cfg, out.spline.first_index(), nullptr, weak);
  out.start = sb.stamp;
  out.end = sb.end_time();
  return out;
}
}  // namespace


// Two sweeps from standing poses with a known relative transform: the
// second registered against the first's surfel map within 1 cm and 0.1 deg.
TEST(Registration, TwoScansWithKnownTransform) {
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 B = A * pose(Vec3(0.25, -0.15, 0.05), 0.05, 0.02);
  const FromRest f = register_from_rest(synth::box_room(), A, B, 1.0, 5);
  EXPECT_GT(f.r.associations, 1000);
  const SplineSample<double> end = f.spline.sample(f.end);
  std::printf("two scans: position error %.5f m, rotation error %.5f deg\n", (end.p - B.translation()).norm(),
              end.q.angularDistance(Quat(B.rotation())) * 180 / M_PI);
  EXPECT_LT((end.p - B.translation()).norm(), 0.01);
  EXPECT_LT(end.q.angularDistance(Quat(B.rotation())) * 180 / M_PI, 0.1);
  // The spline holds still: no spurious motion inside the sweep.
  EXPECT_LT(f.spline.sample(f.start + 0.05).v.norm(), 0.05);
}

TEST(Registration, InformationSeesAllSixDirectionsInARoom) {
  const synth::BoxWorld world = synth::box_room();
  synth::LidarSpec spec;
  std::mt19937_64 rng(6);
  const Iso3 A = pose(Vec3(0.0, 0.0, 1.5), 0.0);
  const Scan s = synth::sweep(world, spec, [&](double) { return A; }, 0.0, 0, &rng);
  MarsConfig cfg;
  LocalSurfelMap map(cfg.grid, cfg.max_keyframes, cfg.min_surfel_points);
  map.add_keyframe(to_world(s, A), A.translation());
  ScanSurfelBuilder builder(cfg.grid);
  WindowScan w;
  w.stamp = s.stamp;
  w.surfels = builder.build(s, cfg.segments, cfg.min_surfel_points);
  index_segments(&w, cfg.segments);
  UniformSpline spline(-0.1, 0.1);
  ControlPoint c;
  c.q = Quat(A.rotation());
  c.p = A.translation();
  for (int k = 0; k < 5; ++k) spline.push_back(c);
  const RegistrationResult r = register_window(&spline, {&w}, map, cfg, spline.first_index());
  Eigen::SelfAdjointEigenSolver<Mat6> es(r.information);
  EXPECT_GT(es.eigenvalues()(0), 0.0);
  const Mat3 Htt = r.information.topLeftCorner<3, 3>();
  Eigen::SelfAdjointEigenSolver<Mat3> et(Htt);
  EXPECT_GT(et.eigenvalues()(0) / et.eigenvalues()(2), 0.05);  // a room constrains every axis
}

namespace {
/// Marginal translation information along unit direction d.
double translation_information(const RegistrationResult& r, const Vec3& d) {
  const Mat6& H = r.information;
  const Mat3 marginal = H.topLeftCorner<3, 3>() - H.topRightCorner<3, 3>() *
                                                     (H.bottomRightCorner<3, 3>() + Mat3::Identity() * 1e-9)
                                                         .ldlt()
                                                         .solve(H.bottomLeftCorner<3, 3>());
  return d.dot(marginal * d);
}
}  // namespace

// In a corridor a surfel's in-plane mean is where the beams fell in its
// cell, a pattern that moves with the sensor: MARS's distribution-to-
// distribution distance counts it as information along the axis.
// extent_weight 0 (plane-to-plane) leaves the axis only what the geometry
// gives (the far end walls), and the walls' normals keep theirs.
TEST(Registration, ExtentWeightTakesTheSamplingPatternOutOfACorridorsAxis) {
  synth::BoxWorld world;  // 400 m long: its ends are out of range, the geometry knows nothing along it
  world.rooms.push_back(Box{Vec3(-200, -1.25, 0), Vec3(200, 1.25, 3)});
  const Iso3 A = pose(Vec3(0.0, 0.0, 1.5), 0.0);
  const Iso3 B = pose(Vec3(0.3, 0.0, 1.5), 0.0);
  const FromRest f1 = register_from_rest(world, A, B, 1.0, 11), f0 = register_from_rest(world, A, B, 0.0, 11);
  const RegistrationResult &r1 = f1.r, &r0 = f0.r;
  const SplineSample<double> end1 = f1.spline.sample(f1.end), end0 = f0.spline.sample(f0.end);
  const double axis1 = translation_information(r1, Vec3::UnitX()), axis0 = translation_information(r0, Vec3::UnitX());
  const double across1 = translation_information(r1, Vec3::UnitY()), across0 = translation_information(r0, Vec3::UnitY());
  std::printf("corridor axis information: %.3g (extent_weight 1) vs %.3g (0); across: %.3g vs %.3g; "
              "axis error %.3f vs %.3f m\n",
              axis1, axis0, across1, across0, std::abs(end1.p.x() - B.translation().x()),
              std::abs(end0.p.x() - B.translation().x()));
  // What stays along the axis is the surfels' normals tilted by the range
  // noise (a few degrees: sin^2 of it, 0.005 of the walls' own), which no
  // pair weighting removes; MARS's eigenvalue test calls it degenerate.
  EXPECT_LT(axis0, 0.8 * axis1);
  EXPECT_LT(axis0 / across0, 0.02);
  EXPECT_GT(across0, 0.9 * across1);
  EXPECT_LT(across0, 1.1 * across1);
}

// Along an axis named unlocalizable (WeakAxes, from the sweep before) a
// pair counts only if it constrains the axis strongly, as the localizability
// test counts it: a wall pair whose normal noise tilted 3 degrees towards
// the axis gives nothing along it, a cabinet's face across the axis keeps
// all it has.
TEST(WeakAxes, OnlyThePairsThatConstrainAnAxisStronglyCountAlongIt) {
  const WeakAxes axis{{Vec3::UnitX()}};
  const double tilt = 3 * M_PI / 180, var = 1e-4;
  const Vec3 wall_normal(std::sin(tilt), std::cos(tilt), 0);
  const Mat3 wall = wall_normal * wall_normal.transpose() / var;
  const Mat3 w = without_weak_share(wall, axis);
  EXPECT_NEAR(Vec3::UnitX().dot(w * Vec3::UnitX()), 0.0, 1e-9);
  EXPECT_NEAR(Vec3::UnitY().dot(w * Vec3::UnitY()), std::cos(tilt) * std::cos(tilt) / var, 1e-6);
  const Mat3 face = Vec3::UnitX() * Vec3::UnitX().transpose() / var;
  EXPECT_TRUE(without_weak_share(face, axis).isApprox(face));
  const Vec3 diagonal = Vec3(1, 1, 0).normalized();  // half its information along the axis: strong
  const Mat3 slanted = diagonal * diagonal.transpose() / var;
  EXPECT_TRUE(without_weak_share(slanted, axis).isApprox(slanted));
  EXPECT_TRUE(without_weak_share(wall, WeakAxes{}).isApprox(wall));
  // A line pair loses its second direction first: here a column's trace on
  // the wall, its cross direction the axis, strong until it is taken out.
  const Mat3 line = (wall_normal * wall_normal.transpose() + Vec3::UnitX() * Vec3::UnitX().transpose()) / var;
  const Vec3 cross = Vec3::UnitX() / std::sqrt(var);
  EXPECT_NEAR(Vec3::UnitX().dot(without_weak_share(line, axis) * Vec3::UnitX()),
              (1.0 + std::sin(tilt) * std::sin(tilt)) / var, 1e-6);
  EXPECT_NEAR(Vec3::UnitX().dot(without_weak_share(line, axis, cross) * Vec3::UnitX()), 0.0, 1e-6);
}

// In a registration the same: across the corridor every wall pair is strong
// and nothing changes; along it the information can only fall.
TEST(Registration, AnUnlocalizableAxisKeepsItsStrongPairsOnly) {
  synth::BoxWorld world;
  world.rooms.push_back(Box{Vec3(-200, -1.25, 0), Vec3(200, 1.25, 3)});
  const Iso3 A = pose(Vec3(0.0, 0.0, 1.5), 0.0);
  const Iso3 B = pose(Vec3(0.05, 0.0, 1.5), 0.0);
  const FromRest all = register_from_rest(world, A, B, 0.0, 11);
  const FromRest strong = register_from_rest(world, A, B, 0.0, 11, WeakAxes{{Vec3::UnitX()}});
  const double axis_all = translation_information(all.r, Vec3::UnitX());
  const double axis_strong = translation_information(strong.r, Vec3::UnitX());
  const double across_all = translation_information(all.r, Vec3::UnitY());
  const double across_strong = translation_information(strong.r, Vec3::UnitY());
  std::printf("corridor axis information %.3g of all pairs, %.3g of the strong ones; across %.3g vs %.3g\n", axis_all,
              axis_strong, across_all, across_strong);
  EXPECT_GT(across_strong, 0.95 * across_all);
  EXPECT_LT(across_strong, 1.05 * across_all);
  EXPECT_LT(axis_strong, axis_all);
  // What is left along the axis comes from pairs the sampling pattern shapes
  // whole (a corner's cell, a column's trace): see docs/simulator.md, tunnel.
  EXPECT_LT(axis_strong / across_strong, 0.02);
}

// The pair weights one by one: a plane keeps its normal's information and
// extent_weight of the in-plane part, a line extent_weight of its axis's,
// a blob (a corner's cell) all of it.
TEST(PairInformation, ScalesOnlyTheExtendedDirections) {
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  auto cov = [&](double a, double b, double c) { return Mat3(R * Vec3(a, b, c).asDiagonal() * R.transpose()); };
  auto along = [&](const Mat3& omega, int axis) {
    const Vec3 d = R.col(axis);
    return d.dot(omega * d);
  };
  const Mat3 plane = cov(1e-4, 1e-2, 2e-2), line = cov(1e-4, 1.5e-4, 1e-2), blob = cov(1e-4, 2e-4, 2.5e-4);
  EXPECT_TRUE(pair_information(plane, 1.0).isApprox(plane.inverse(), 1e-9));
  const Mat3 half = pair_information(plane, 0.5);
  EXPECT_NEAR(along(half, 0), 1e4, 1e-6);
  EXPECT_NEAR(along(half, 1), 0.5 * 1e2, 1e-8);
  EXPECT_NEAR(along(half, 2), 0.5 * 50, 1e-8);
  const Mat3 p2p = pair_information(plane, 0.0);
  EXPECT_TRUE(p2p.isApprox(R.col(0) * R.col(0).transpose() * 1e4, 1e-9));
  Vec3 cross;
  const Mat3 l = pair_information(line, 0.0, &cross);
  EXPECT_NEAR(along(l, 0), 1e4, 1e-6);
  EXPECT_NEAR(along(l, 1), 1.0 / 1.5e-4, 1e-6);
  EXPECT_NEAR(along(l, 2), 0.0, 1e-9);
  // Where an axis is unlocalizable a line keeps its narrowest direction
  // only: its second (a ring's or a column's trace across the surface it
  // lies on) is scaled like its axis.
  const Mat3 l_narrow = l - cross * cross.transpose();
  EXPECT_NEAR(along(l_narrow, 0), 1e4, 1e-6);
  EXPECT_NEAR(along(l_narrow, 1), 0.0, 1e-6);
  const Mat3 l_half = pair_information(line, 0.5, &cross);
  EXPECT_NEAR(along(Mat3(l_half - cross * cross.transpose()), 1), 0.5 / 1.5e-4, 1e-6);
  pair_information(plane, 0.0, &cross);
  EXPECT_EQ(cross, Vec3::Zero());  // a plane has no second narrow direction
  EXPECT_TRUE(pair_information(blob, 0.0).isApprox(blob.inverse(), 1e-9));
}

// Where the geometry constrains every direction the plane-to-plane pairs
// register a known transform as well as MARS's own.
TEST(Registration, ExtentWeightZeroStillRegistersARoom) {
  const synth::BoxWorld world = synth::box_room();
  const Iso3 A = pose(Vec3(-1.0, 0.5, 1.5), 0.2);
  const Iso3 B = A * pose(Vec3(0.25, -0.15, 0.05), 0.05, 0.02);
  const FromRest f = register_from_rest(world, A, B, 0.0, 5);
  const SplineSample<double> end = f.spline.sample(f.end);
  EXPECT_LT((end.p - B.translation()).norm(), 0.01);
  EXPECT_LT(end.q.angularDistance(Quat(B.rotation())) * 180 / M_PI, 0.1);
}
