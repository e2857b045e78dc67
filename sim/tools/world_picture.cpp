// world_picture: pictures of a world for the docs (issue 23): a shaded
// perspective view by ray casting, and one LiDAR sweep from a pose as points.
//   world_picture (WORLD.yaml | --generate KIND SEED L W H DENSITY)
//                 [--view X Y Z YAW PITCH --out FILE.ppm [--size W H] [--fov DEG]]
//                 [--scan X Y Z --out FILE.csv [--no-smoke]]
// The view is shaded by the surface's angle to the ray and fogged with depth
// (ground green-grey, everything else stone); smoke is drawn as haze by the
// fraction of rays it would return. The scan is the OS0-128 with the range
// artefacts on; CSV columns x, y, z, range in the sensor frame (map-aligned).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "kestrel/sim/sim.hpp"

using namespace kestrel;
using namespace kestrel::sim;

namespace {

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "world_picture: " << why << "\n"
            << "usage: world_picture (WORLD.yaml | --generate KIND SEED L W H DENSITY)\n"
               "         [--view X Y Z YAW PITCH --out FILE.ppm [--size W H] [--fov DEG]]\n"
               "         [--scan X Y Z --out FILE.csv [--no-smoke]]\n";
  std::exit(2);
}

double num(char** argv, int i, int argc) {
  if (i >= argc) usage("missing a number");
  char* end = nullptr;
  const double v = std::strtod(argv[i], &end);
  if (!end || *end) usage(std::string("not a number: ") + argv[i]);
  return v;
}

/// Share of a beam along o + s d, s in [0, range], that the smoke returns.
double smoke_share(const WorldSpec& w, const Vec3& o, const Vec3& d, double range) {
  double optical = 0;
  for (const SmokeSpec& s : w.smoke) {
    double t0 = 0, t1 = range;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        if (o[k] < s.region.min[k] || o[k] > s.region.max[k]) t1 = -1;
        continue;
      }
      double a = (s.region.min[k] - o[k]) / d[k], b = (s.region.max[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t1 > t0) optical += s.return_rate * (t1 - t0);
  }
  return 1.0 - std::exp(-optical);
}

void render(const World& w, const Vec3& eye, double yaw, double pitch, int W, int H, double fov_deg,
            const std::string& out) {
  const Mat3 R = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY())).toRotationMatrix();  // positive pitch looks down
  const double f = 0.5 * W / std::tan(0.5 * fov_deg * M_PI / 180);
  const Vec3 sun = Vec3(0.4, 0.3, 0.86).normalized();
  std::ofstream ppm(out, std::ios::binary);
  if (!ppm) usage("cannot write " + out);
  ppm << "P6\n" << W << " " << H << "\n255\n";
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Vec3 d = (R * Vec3(f, -(u - 0.5 * W), -(v - 0.5 * H))).normalized();
      Vec3 c(0.78, 0.84, 0.92);  // sky
      double range = 200;
      if (const auto hit = w.raycast(eye, d, 200.0, 0.0)) {
        range = hit->range;
        const double lambert = 0.35 + 0.65 * std::abs(hit->normal.dot(sun));
        const Vec3 albedo = hit->kind == HitKind::Ground ? Vec3(0.55, 0.6, 0.45) : Vec3(0.75, 0.72, 0.68);
        const double fog = std::exp(-range / 80.0);
        c = fog * lambert * albedo + (1 - fog) * c;
      }
      const double haze = smoke_share(w.spec(), eye, d, range);
      c = (1 - haze) * c + haze * Vec3(0.45, 0.43, 0.42);
      for (int k = 0; k < 3; ++k) ppm.put(char(std::lround(255 * std::clamp(c[k], 0.0, 1.0))));
    }
}

void scan(const World& w, const Vec3& at, bool smoke, const std::string& out) {
  WorldSpec spec = w.spec();
  if (!smoke) spec.smoke.clear();
  const World world(spec);
  LidarConfig c;
  c.range_noise_per_m = 0.0005;
  c.beam_divergence = 0.0061;
  c.mixed_pixel_prob = 0.5;
  c.detection_range = 55.0;
  const LidarModel lidar(c);
  Rng rng(1);
  Iso3 T = Iso3::Identity();
  T.translation() = at;
  const Scan s = lidar.sweep(world, [&](double) { return T; }, 0.0, rng, 0);
  std::ofstream csv(out);
  if (!csv) usage("cannot write " + out);
  csv << "x,y,z,range\n";
  for (const LidarPoint& p : s.points)
    csv << p.x << "," << p.y << "," << p.z << "," << std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z) << "\n";
  std::cout << out << ": " << s.points.size() << " points\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage("no world");
  WorldSpec spec;
  int i = 1;
  try {
    if (std::string(argv[1]) == "--generate") {
      if (argc < 8) usage("--generate KIND SEED L W H DENSITY");
      GeneratorRef ref;
      ref.kind = argv[2];
      ref.seed = uint64_t(num(argv, 3, argc));
      ref.size = Vec3(num(argv, 4, argc), num(argv, 5, argc), num(argv, 6, argc));
      ref.density = num(argv, 7, argc);
      spec = generate_world(ref);
      i = 8;
    } else {
      spec = load_world_spec(argv[1]);
      i = 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "world_picture: " << e.what() << "\n";
    return 1;
  }
  const World world(spec);
  enum { None, View, Scanning } mode = None;
  Vec3 at = Vec3::Zero();
  double yaw = 0, pitch = 0, fov = 70;
  int W = 800, H = 450;
  bool smoke = true;
  std::string out;
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--view") {
      mode = View;
      at = Vec3(num(argv, i + 1, argc), num(argv, i + 2, argc), num(argv, i + 3, argc));
      yaw = num(argv, i + 4, argc) * M_PI / 180;
      pitch = num(argv, i + 5, argc) * M_PI / 180;
      i += 5;
    } else if (a == "--scan") {
      mode = Scanning;
      at = Vec3(num(argv, i + 1, argc), num(argv, i + 2, argc), num(argv, i + 3, argc));
      i += 3;
    } else if (a == "--size") {
      W = int(num(argv, i + 1, argc));
      H = int(num(argv, i + 2, argc));
      i += 2;
    } else if (a == "--fov") {
      fov = num(argv, ++i, argc);
    } else if (a == "--out") {
      if (++i >= argc) usage("--out needs a file");
      out = argv[i];
    } else if (a == "--no-smoke") {
      smoke = false;
    } else {
      usage("unknown argument " + a);
    }
  }
  if (mode == None || out.empty()) usage("give --view or --scan, and --out");
  if (mode == View) render(world, at, yaw, pitch, W, H, fov, out);
  else scan(world, at, smoke, out);
  return 0;
}
