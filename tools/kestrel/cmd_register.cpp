// `kestrel register`: registers two scan files with any odometry plugin and
// prints T_target_source, as fast_gicp's or small_gicp's align tools do.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "kestrel/loader.hpp"
#include "offline_support.hpp"
#include "scan_file.hpp"
#include "scan_pair.hpp"
#include "text_table.hpp"

namespace kestrel::cli {

namespace {
constexpr const char* kUsage =
    "usage: kestrel register TARGET SOURCE --plugin NAME [--initial x y z qx qy qz qw] [--params FILE]\n"
    "                        [--period S] [--aligned-out FILE.pcd] [key=value ...]";

Iso3 parse_initial(const std::string& text) {
  const std::vector<double> v = odom::parse_numbers(text, "--initial: ");
  if (v.size() != 7) throw std::invalid_argument("--initial takes 7 numbers: x y z qx qy qz qw\n" + std::string(kUsage));
  const Quat q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-6)) throw std::invalid_argument("--initial: the quaternion is zero");
  Iso3 T = Iso3::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Vec3(v[0], v[1], v[2]);
  return T;
}
}  // namespace

int cmd_register(const Args& in) {
  Args args = in;
  const std::string plugin = take_option(args, "--plugin");
  const std::string params_file = take_option(args, "--params");
  const std::string period_text = take_option(args, "--period");
  const std::string aligned_out = take_option(args, "--aligned-out");
  // --initial takes seven words.
  std::string initial_text;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] != "--initial") continue;
    if (i + 7 >= args.size())
      throw std::invalid_argument("--initial takes 7 numbers: x y z qx qy qz qw\n" + std::string(kUsage));
    for (size_t k = 1; k <= 7; ++k) initial_text += args[i + k] + " ";
    args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 8);
    break;
  }
  std::vector<std::string> files, overrides;
  for (const std::string& a : args) {
    if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option '" + a + "'\n" + kUsage);
    (a.find('=') != std::string::npos ? overrides : files).push_back(a);
  }
  if (plugin.empty() || files.size() != 2) throw std::invalid_argument(kUsage);
  const Iso3 initial = initial_text.empty() ? Iso3::Identity() : parse_initial(initial_text);

  scanio::ReadOptions opt;
  if (!period_text.empty()) opt.period = std::stod(period_text);
  // A file without per-point times is a cloud of one instant here (a map, a
  // submap, a deskewed scan), not a raw sweep to be timed by azimuth.
  opt.azimuth_times = false;
  const Scan target = scanio::read_scan(files[0], opt);
  const Scan source = scanio::read_scan(files[1], opt);

  PluginRegistry reg;
  const PluginInfo& info = reg.find("odometry", plugin);
  const Params params = plugin_params(*info.schema, "odometry", plugin, params_file, overrides);
  const auto w0 = std::chrono::steady_clock::now();
  ScanPairResult r;
  try {
    r = register_scan_pair(reg, plugin, params, target, source, initial, !aligned_out.empty());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("register " + files[0] + " " + files[1] + ": " + e.what());
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();

  const Iso3& T = r.T_target_source;
  const Quat q(T.rotation());
  std::printf("register %s: %s <- %s (%zu <- %zu points), %s, %.1f ms\n", plugin.c_str(), files[0].c_str(),
              files[1].c_str(), target.points.size(), source.points.size(), r.method.c_str(), ms);
  std::printf("T_target_source:\n");
  for (int i = 0; i < 4; ++i)
    std::printf("  %12.9f %12.9f %12.9f %12.9f\n", T(i, 0), T(i, 1), T(i, 2), T(i, 3));
  std::printf("x y z qx qy qz qw: %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", T.translation().x(), T.translation().y(),
              T.translation().z(), q.x(), q.y(), q.z(), q.w());
  std::printf("std (m, rad): position %.4f %.4f %.4f, rotation %.5f %.5f %.5f\n", std::sqrt(r.covariance(0, 0)),
              std::sqrt(r.covariance(1, 1)), std::sqrt(r.covariance(2, 2)), std::sqrt(r.covariance(3, 3)),
              std::sqrt(r.covariance(4, 4)), std::sqrt(r.covariance(5, 5)));
  std::printf("degenerate: %s%s%s\n", r.degenerate ? "yes" : "no", r.note.empty() ? "" : " - ", r.note.c_str());
  if (!aligned_out.empty()) {
    scanio::write_points(aligned_out, r.source_in_target);
    std::printf("source in the target frame -> %s\n", aligned_out.c_str());
  }
  return 0;
}

}  // namespace kestrel::cli
