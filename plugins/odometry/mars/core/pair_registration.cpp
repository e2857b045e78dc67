#include "pair_registration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "degeneracy.hpp"
#include "input_filter.hpp"
#include "scan_checks.hpp"

namespace kestrel::mars {

namespace {
constexpr double kYawStart = 15.0 * M_PI / 180.0;  ///< the other starts, either way about the vertical

void check(const Scan& scan, const char* which) {
  try {
    odom::check_scan(scan, std::nullopt);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(which) + " scan: " + e.what());
  }
}

}  // namespace

PairRegistration register_pair(const MarsConfig& cfg_in, const Iso3& T_base_lidar, const Scan& target_raw,
                               const Scan& source_raw, const Iso3& initial, std::vector<Vec3f>* source_in_target) {
  cfg_in.validate();
  // The same input filter as in flight; the points returned are all of the source's.
  odom::FilterCounts dropped;
  Scan target_kept, source_kept;
  const Scan& target =
      odom::filter_scan(target_raw, cfg_in.input, T_base_lidar, &target_kept, &dropped) ? target_kept : target_raw;
  const Scan& source =
      odom::filter_scan(source_raw, cfg_in.input, T_base_lidar, &source_kept, &dropped) ? source_kept : source_raw;
  check(target, "target");
  check(source, "source");
  // A pair has no next sweep to finish what its rounds leave: more of them,
  // each ending early once the pose settles.
  MarsConfig cfg = cfg_in;
  cfg.iterations = std::max(cfg.iterations, 10);
  // Nor has it a motion model: its guess may be off by metres and tens of
  // degrees at ranges where the flight's coarsest cells (1 m) cannot reach,
  // so its grid starts two levels coarser (4 m) over the same finest cells.
  cfg.grid.levels += 2;
  cfg.grid.coarsest_cell *= 4.0;
  WorkerPool pool(cfg.workers);

  // The target, held still, in its own base_link (the map frame here).
  std::vector<Eigen::Vector3f> target_points(target.points.size());
  for (size_t k = 0; k < target.points.size(); ++k) {
    const LidarPoint& p = target.points[k];
    target_points[k] = (T_base_lidar * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>();
  }
  const Iso3 T0 = initial * T_base_lidar;  // the source's LiDAR in the map, as guessed
  LocalSurfelMap map(cfg.grid, 1, cfg.min_surfel_points);
  // Centred between both sensors: the finest levels cover where both see detail.
  map.add_keyframe(std::move(target_points), 0.5 * (T_base_lidar.translation() + T0.translation()), &pool);

  WindowScan ws;
  ws.stamp = source.stamp;
  ws.period = source.period;
  ScanSurfelBuilder builder(cfg.grid);
  ws.surfels = builder.build(source, cfg.segments, cfg.min_surfel_points, &pool);
  index_segments(&ws, cfg.segments);

  UniformSpline spline =
      UniformSpline::held_at(source.stamp, cfg.knot_spacing, Quat(T0.rotation()), T0.translation(), source.end_time());

  PairRegistration out;
  // Several starts about the vertical: a street or a corridor lets a sweep
  // turned by 15 degrees slide along it instead of turning back, which no
  // step of the nearest-surfel alignment can tell from the truth; the start
  // whose alignment fits the most of the sweep wins. Roll and pitch need no
  // such search: the ground and gravity hold them.
  const Eigen::Vector3d pivot = T0.translation();
  double best_fit = -1.0;
  for (const double yaw : {0.0, kYawStart, -kYawStart}) {
    Iso3 turn = Iso3::Identity();
    turn.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    turn.translation() = pivot - turn.linear() * pivot;
    UniformSpline start = spline;
    apply_correction(&start, start.first_index(), turn);
    CoarseAlignment a = coarse_align(start, ws, map, cfg, true, &pool);
    if (a.fit <= best_fit) continue;
    best_fit = a.fit;
    a.correction = a.correction * turn;
    out.coarse = a;
  }
  apply_correction(&spline, spline.first_index(), out.coarse.correction);
  out.fine = register_window(&spline, {&ws}, map, cfg, spline.first_index(), &pool);

  const Iso3 T_map_lidar = to_iso(spline.sample(source.stamp));
  out.T_target_source = T_map_lidar * T_base_lidar.inverse();
  const odom::DegeneracyReport d = odom::check_degeneracy(out.fine.information, cfg.degeneracy_ratio);
  out.degenerate = d.degenerate || out.fine.associations < 50;
  out.note = d.note;
  if (out.fine.associations < 50) out.note += "only " + std::to_string(out.fine.associations) + " surfel associations; ";
  // The information is about the LiDAR at the source's end: moved to base_link.
  const Iso3 T_end = to_iso(spline.sample(source.end_time()));
  const Eigen::Vector3d lever = T_end.rotation() * T_base_lidar.inverse().translation();
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = -hat<double>(lever);
  out.covariance = J * odom::covariance_from_information(out.fine.information) * J.transpose();

  if (source_in_target) {
    source_in_target->resize(source_raw.points.size());
    for (size_t k = 0; k < source_raw.points.size(); ++k) {
      const LidarPoint& p = source_raw.points[k];
      const Iso3 T = to_iso(spline.sample(source.stamp + p.time));
      (*source_in_target)[k] = (T * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>();
    }
  }
  return out;
}

}  // namespace kestrel::mars
