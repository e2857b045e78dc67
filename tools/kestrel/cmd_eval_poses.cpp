// `kestrel eval-poses REFERENCE ESTIMATE`: ATE after SE(3) alignment (evo's
// `ape --align`), RPE per distance (evo's `rpe --delta 1 --delta_unit m`) and
// KITTI-style drift, on TUM or KITTI pose files; optionally a top-down plot.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "offline_support.hpp"
#include "pose_file.hpp"
#include "trajectory_metrics.hpp"
#include "tum_io.hpp"

namespace kestrel::cli {

namespace {
constexpr const char* kUsage =
    "usage: kestrel eval-poses REFERENCE ESTIMATE [--plot OUT.png] [--times TIMES.txt] [--max-dt S]\n"
    "                          [--delta M] [--json OUT.json]";

// Pairs by time stamp, or by row when a KITTI file has no stamps (as evo's kitti mode).
std::vector<odom::PosePair> pair_up(const odom::PoseTrack& ref, const odom::PoseTrack& est, const std::string& ref_file,
                                    const std::string& est_file, double max_dt) {
  if (!ref.stamped || !est.stamped) {
    if (ref.poses.size() != est.poses.size())
      throw std::invalid_argument("'" + ref_file + "' has " + std::to_string(ref.poses.size()) + " poses and '" +
                                  est_file + "' " + std::to_string(est.poses.size()) +
                                  ": mismatched counts (KITTI files without --times pair up by row)");
    std::vector<odom::PosePair> pairs;
    for (size_t i = 0; i < ref.poses.size(); ++i) pairs.push_back({ref.poses[i].pose, est.poses[i].pose, ref.poses[i].t});
    return pairs;
  }
  if (est.poses.empty()) throw std::invalid_argument("'" + est_file + "' has no poses");
  odom::require_coverage(ref.poses, est.poses.front().t, est.poses.back().t, max_dt, "reference '" + ref_file + "'");
  return odom::associate(ref.poses, est.poses, max_dt);
}

std::vector<StampedPose> estimate_aligned(const std::vector<odom::PosePair>& pairs, const Iso3& T, bool ref) {
  std::vector<StampedPose> out;
  for (const auto& p : pairs) out.push_back({p.t, ref ? p.ref : Pose::from_iso(T * p.est.iso())});
  return out;
}
}  // namespace

int cmd_eval_poses(const Args& in) {
  Args args = in;
  const std::string plot = take_option(args, "--plot");
  const std::string times_file = take_option(args, "--times");
  const std::string json_file = take_option(args, "--json");
  const double max_dt = std::stod(take_option(args, "--max-dt", "0.01"));
  const double delta = std::stod(take_option(args, "--delta", "1.0"));
  if (args.size() != 2) throw std::invalid_argument(kUsage);
  const std::string& ref_file = args[0];
  const std::string& est_file = args[1];

  std::vector<double> times;
  if (!times_file.empty()) times = odom::read_times(times_file);
  const std::vector<double>* tp = times_file.empty() ? nullptr : &times;
  const odom::PoseTrack ref = odom::read_pose_track(ref_file, tp);
  const odom::PoseTrack est = odom::read_pose_track(est_file, tp);
  const std::vector<odom::PosePair> pairs = pair_up(ref, est, ref_file, est_file, max_dt);
  if (pairs.size() < 3)
    throw std::invalid_argument("only " + std::to_string(pairs.size()) + " poses of '" + est_file +
                                "' have a reference pose within " + std::to_string(max_dt) + " s");

  const odom::AteResult ate = odom::absolute_trajectory_error(pairs, true);
  const double length = odom::path_length(pairs);
  std::printf("pairs %zu (reference %zu %s poses, estimate %zu %s poses), reference path %.2f m\n", pairs.size(),
              ref.poses.size(), odom::to_string(ref.format), est.poses.size(), odom::to_string(est.format), length);
  std::printf("ATE (SE(3) aligned)   rmse %.4f m  mean %.4f m  median %.4f m  max %.4f m\n", ate.rmse, ate.mean,
              ate.median, ate.max);
  nlohmann::json j;
  j["pairs"] = pairs.size();
  j["path_length_m"] = length;
  j["ate"] = {{"rmse", ate.rmse}, {"mean", ate.mean}, {"median", ate.median}, {"max", ate.max}};
  if (length >= delta) {
    const odom::RpeResult rpe = odom::relative_pose_error(pairs, delta);
    std::printf("RPE (delta %.2f m)     trans rmse %.4f m  mean %.4f m  rot rmse %.3f deg  (%zu pairs)\n", delta,
                rpe.trans_rmse, rpe.trans_mean, rpe.rot_rmse_deg, rpe.pairs);
    j["rpe"] = {{"delta_m", delta},       {"trans_rmse", rpe.trans_rmse}, {"trans_mean", rpe.trans_mean},
                {"rot_rmse_deg", rpe.rot_rmse_deg}, {"pairs", rpe.pairs}};
  } else {
    std::printf("RPE: reference path shorter than delta = %.2f m\n", delta);
  }
  // KITTI's benchmark averages 100..800 m segments of km-long drives; a
  // two-minute MAV flight is 50-150 m, so the same statistic over 10..80 m.
  const std::vector<double> lengths = {10, 20, 30, 40, 50, 60, 70, 80};
  if (length >= lengths.front()) {
    const odom::DriftResult d = odom::kitti_drift(pairs, lengths);
    std::printf("drift (KITTI-style, %.0f..%.0f m segments)  %.3f %% of distance  %.4f deg/m  (%zu segments)\n",
                d.lengths.front(), d.lengths.back(), d.trans_percent, d.rot_deg_per_m, d.segments);
    j["drift"] = {{"trans_percent", d.trans_percent}, {"rot_deg_per_m", d.rot_deg_per_m}, {"segments", d.segments},
                  {"lengths_m", d.lengths}};
  } else {
    std::printf("drift: reference path shorter than %.0f m\n", lengths.front());
  }
  if (!json_file.empty()) {
    std::ofstream o(json_file);
    o << j.dump(2) << "\n";
    if (!o) throw std::runtime_error("cannot write '" + json_file + "'");
  }
  if (!plot.empty()) {
    namespace fs = std::filesystem;
    const fs::path tmp = fs::temp_directory_path() / ("kestrel_eval_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    odom::write_tum((tmp / "reference.tum").string(), estimate_aligned(pairs, ate.alignment, true));
    odom::write_tum((tmp / "estimate.tum").string(), estimate_aligned(pairs, ate.alignment, false));
    char title[160];
    std::snprintf(title, sizeof(title), "%s vs %s: ATE rmse %.3f m over %.1f m",
                  fs::path(est_file).filename().c_str(), fs::path(ref_file).filename().c_str(), ate.rmse, length);
    const int rc = run_plot_script("plot_trajectories.py",
                                   {(tmp / "reference.tum").string(), (tmp / "estimate.tum").string(), plot, title});
    fs::remove_all(tmp);
    if (rc != 0) {
      std::cerr << "kestrel eval-poses: the plot could not be made\n";
      return 1;
    }
    std::printf("plot: %s\n", plot.c_str());
  }
  return 0;
}

}  // namespace kestrel::cli
