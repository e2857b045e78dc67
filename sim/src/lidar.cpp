#include "kestrel/sim/lidar.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kestrel::sim {

void LidarConfig::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("LiDAR config: " + what); };
  if (rings < 1 || rings > 4096) fail("rings must be in [1, 4096], got " + std::to_string(rings));
  if (columns < 16 || columns > 8192) fail("columns must be in [16, 8192], got " + std::to_string(columns));
  if (!(rate_hz > 0 && rate_hz <= 100)) fail("rate_hz must be in (0, 100]");
  if (!(fov_down >= -M_PI / 2 && fov_up <= M_PI / 2 && fov_down < fov_up)) fail("need -90 deg <= fov_down < fov_up <= 90 deg");
  if (!(min_range >= 0 && max_range > min_range)) fail("need 0 <= min_range < max_range");
  if (!(range_noise >= 0)) fail("range_noise must be >= 0");
  if (!(dropout >= 0 && dropout < 1)) fail("dropout must be in [0, 1)");
  if (!(grazing_cos >= 0 && grazing_cos < 1)) fail("grazing_cos must be in [0, 1)");
  if (!extrinsic.matrix().allFinite()) fail("extrinsic must be finite");
}

LidarModel::LidarModel(const LidarConfig& config) : config_(config) {
  config_.validate();
  const int R = config_.rings, C = config_.columns;
  dirs_.resize(size_t(R) * C);
  masked_.assign(size_t(R) * C, 0);
  const Mat3 Rext = config_.extrinsic.linear();
  const Vec3 o = config_.extrinsic.translation();
  const Box& body = config_.body;
  for (int c = 0; c < C; ++c) {
    const double az = azimuth(c);
    for (int r = 0; r < R; ++r) {
      const double el = elevation(r);
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      dirs_[size_t(c) * R + r] = d.cast<float>();
      if (!config_.mask_body) continue;
      // The airframe is fixed in the LiDAR frame, so which beams it blocks is
      // decided once here (slab test of the beam against the body box).
      const Vec3 db = Rext * d;
      double t0 = 0.0, t1 = config_.max_range;
      for (int k = 0; k < 3 && t0 <= t1; ++k) {
        if (std::abs(db[k]) < 1e-12) {
          if (o[k] < body.min[k] || o[k] > body.max[k]) t0 = t1 + 1;
          continue;
        }
        double a = (body.min[k] - o[k]) / db[k], b = (body.max[k] - o[k]) / db[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
      }
      masked_[size_t(c) * R + r] = t0 <= t1 ? 1 : 0;
    }
  }
}

double LidarModel::elevation(int ring) const {
  if (config_.rings == 1) return 0.5 * (config_.fov_down + config_.fov_up);
  return config_.fov_down + ring * (config_.fov_up - config_.fov_down) / (config_.rings - 1);
}

double LidarModel::azimuth(int column) const { return 2.0 * M_PI * column / config_.columns; }

double LidarModel::column_time(int column) const { return config_.period() * column / config_.columns; }

bool LidarModel::masked(int ring, int column) const {
  if (ring < 0 || ring >= config_.rings || column < 0 || column >= config_.columns)
    throw std::invalid_argument("LidarModel::masked: ring/column out of range");
  return masked_[size_t(column) * config_.rings + ring] != 0;
}

Scan LidarModel::sweep(const World& world, const PoseFn& lidar_pose_at, double t_start, Rng& rng, uint64_t seq) const {
  if (!lidar_pose_at) throw std::invalid_argument("LidarModel::sweep: no pose function");
  if (!std::isfinite(t_start)) throw std::invalid_argument("LidarModel::sweep: t_start is not finite");
  return SweepInProgress(*this, t_start, rng, seq).finish(world, lidar_pose_at);
}

LidarModel::SweepInProgress::SweepInProgress(const LidarModel& model, double t_start, Rng& rng, uint64_t seq)
    : model_(&model), scan_(std::make_shared<Scan>()), noise_(rng()) {
  if (!std::isfinite(t_start)) throw std::invalid_argument("LidarModel::sweep: t_start is not finite");
  scan_->seq = seq;
  scan_->stamp = t_start;
  scan_->period = model.config_.period();
  // Every beam's return fits: the points never move while the sweep grows
  // (progress() hands out their address).
  scan_->points.reserve(size_t(model.config_.rings) * model.config_.columns);
}

void LidarModel::SweepInProgress::cast_before(const World& world, const PoseFn& lidar_pose_at, double t) {
  if (!lidar_pose_at) throw std::invalid_argument("LidarModel::sweep: no pose function");
  const int C = model_->config_.columns;
  for (; next_column_ < C; ++next_column_) {
    // The firing instant exactly as sweep() has always computed it.
    const double t_fire = scan_->stamp + double(float(model_->column_time(next_column_)));
    if (!(t_fire < t)) break;
    const Iso3 T = lidar_pose_at(t_fire);
    if (!T.matrix().allFinite()) throw std::invalid_argument("LidarModel::sweep: pose function returned a non-finite pose");
    model_->fire_column(next_column_, world, T, scan_->stamp, noise_, *scan_);
  }
}

ScanProgress LidarModel::SweepInProgress::progress() const {
  ScanProgress p;
  p.seq = scan_->seq;
  p.stamp = scan_->stamp;
  p.period = scan_->period;
  p.points = scan_->points.data();
  p.count = scan_->points.size();
  p.owner = scan_;
  return p;
}

Scan LidarModel::SweepInProgress::finish(const World& world, const PoseFn& lidar_pose_at) {
  return std::move(*finish_shared(world, lidar_pose_at));
}

std::shared_ptr<Scan> LidarModel::SweepInProgress::finish_shared(const World& world, const PoseFn& lidar_pose_at) {
  cast_before(world, lidar_pose_at, INFINITY);
  return std::move(scan_);
}

void LidarModel::fire_column(int c, const World& world, const Iso3& T, double t_start, NoiseStream& noise, Scan& scan) const {
  const int R = config_.rings;
  // Per-column scratch, on the stack for the usual ring counts.
  constexpr int kStack = 256;
  Vec3f dirs_stack[kStack];
  int ring_stack[kStack];
  float range_stack[kStack], cos_stack[kStack];
  std::vector<Vec3f> dirs_heap;
  std::vector<int> ring_heap;
  std::vector<float> range_heap, cos_heap;
  Vec3f* world_dirs = dirs_stack;
  int* ring_of = ring_stack;
  float *ranges = range_stack, *cosi = cos_stack;
  if (R > kStack) {
    dirs_heap.resize(R), ring_heap.resize(R), range_heap.resize(R), cos_heap.resize(R);
    world_dirs = dirs_heap.data(), ring_of = ring_heap.data(), ranges = range_heap.data(), cosi = cos_heap.data();
  }
  const float sigma = float(config_.range_noise);
  const float min_r = float(config_.min_range), max_r = float(config_.max_range);
  const float grazing = float(config_.grazing_cos), drop = float(config_.dropout);
  const float tc = float(column_time(c));
  const Eigen::Matrix3f Rw = T.linear().cast<float>();
  int n = 0;
  for (int r = 0; r < R; ++r) {
    const size_t i = size_t(c) * R + r;
    if (masked_[i]) continue;
    world_dirs[n] = Rw * dirs_[i];
    ring_of[n++] = r;
  }
  if (n == 0) return;
  // Cast a little past max_range so that noise can push a return either way.
  world.raycast_fan(T.translation(), world_dirs, n, 0.0f, max_r + 0.1f, t_start + tc, ranges, cosi);
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(ranges[k])) continue;
    // Draw both numbers for every hit, so that changing one parameter does
    // not shift the random stream of all later points.
    const float u = noise.uniform();
    const float e = sigma * noise.normal();
    float p_drop = drop;
    if (cosi[k] < grazing) p_drop += (1.f - drop) * (1.f - cosi[k] / grazing);
    if (u < p_drop) continue;
    const float range = ranges[k] + e;
    if (range < min_r || range > max_r) continue;
    const int r = ring_of[k];
    const Vec3f p = range * dirs_[size_t(c) * R + r];
    LidarPoint lp;
    lp.x = p.x();
    lp.y = p.y();
    lp.z = p.z();
    lp.time = tc;
    // Lambertian return over range squared, in the sensor's 16-bit scale.
    lp.intensity = std::min(65535.f, 2000.f * cosi[k] / std::max(1.f, range * range) * 100.f);
    lp.ring = uint16_t(r);
    lp.column = uint16_t(c);
    scan.points.push_back(lp);
  }
}

}  // namespace kestrel::sim
