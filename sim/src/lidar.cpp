#include "kestrel/sim/lidar.hpp"
#include "kestrel/portable_random.hpp"

#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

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
  if (!(range_noise_per_m >= 0)) fail("range_noise_per_m must be >= 0");
  if (!(beam_divergence >= 0 && beam_divergence < 0.1)) fail("beam_divergence must be in [0, 0.1) rad");
  if (!(mixed_pixel_prob >= 0 && mixed_pixel_prob <= 1)) fail("mixed_pixel_prob must be in [0, 1]");
  if (!(mixed_pixel_edge > 0)) fail("mixed_pixel_edge must be > 0");
  if (!(detection_range >= 0)) fail("detection_range must be >= 0 (0: off)");
  if (!(reflectivity > 0 && reflectivity <= 1)) fail("reflectivity must be in (0, 1]");
  if (!(calibration_error >= 0 && calibration_error < 0.1)) fail("calibration_error must be in [0, 0.1) rad");
  if (!(stamp_jitter >= 0 && stamp_jitter < 0.05)) fail("stamp_jitter must be in [0, 0.05) s");
  if (!(packet_loss >= 0 && packet_loss < 1)) fail("packet_loss must be in [0, 1)");
  if (!(sweep_loss >= 0 && sweep_loss < 1)) fail("sweep_loss must be in [0, 1)");
}

std::vector<Box> airframe_m210() {
  // base_link at the body's centre; arms along the diagonals, props 0.43 m out, legs below.
  std::vector<Box> parts;
  for (const double sx : {-1.0, 1.0})
    for (const double sy : {-1.0, 1.0}) {
      const Vec3 tip(0.30 * sx, 0.30 * sy, 0.10);
      parts.push_back({tip - Vec3(0.12, 0.12, 0.01), tip + Vec3(0.12, 0.12, 0.01)});  // prop disc
      parts.push_back({Vec3(std::min(0.0, tip.x()), std::min(0.0, tip.y()), 0.06),     // arm
                       Vec3(std::max(0.0, tip.x()), std::max(0.0, tip.y()), 0.09)});
    }
  for (const double sy : {-1.0, 1.0})  // landing legs, in front of and behind the LiDAR
    parts.push_back({Vec3(-0.02, 0.20 * sy - 0.02, -0.40), Vec3(0.02, 0.20 * sy + 0.02, -0.05)});
  return parts;
}

namespace {

/// Range along the unit ray o + t d to the box, or -1 if it misses (slab test).
double ray_box(const Vec3& o, const Vec3& d, const Box& b, double max_range) {
  double t0 = 0.0, t1 = max_range;
  for (int k = 0; k < 3 && t0 <= t1; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < b.min[k] || o[k] > b.max[k]) return -1.0;
      continue;
    }
    double a = (b.min[k] - o[k]) / d[k], c = (b.max[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 ? t0 : -1.0;
}

/// The part [t_in, t_out] of the ray o + t d (t in [0, t_max]) inside box b; false if none.
bool ray_in_box(const Vec3f& o, const Vec3f& d, const Box& b, float t_max, float* t_in, float* t_out) {
  float t0 = 0.f, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    const float lo = float(b.min[k]), hi = float(b.max[k]);
    if (std::abs(d[k]) < 1e-9f) {
      if (o[k] < lo || o[k] > hi) return false;
      continue;
    }
    float a = (lo - o[k]) / d[k], c = (hi - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  *t_in = t0;
  *t_out = t1;
  return true;
}

Vec3 beam(double el, double az) { return Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)); }

}  // namespace

LidarModel::LidarModel(const LidarConfig& config) : config_(config) {
  config_.validate();
  const int R = config_.rings, C = config_.columns;
  dirs_.resize(size_t(R) * C);
  masked_.assign(size_t(R) * C, 0);
  const Mat3 Rext = config_.extrinsic.linear();
  const Vec3 o = config_.extrinsic.translation();
  std::vector<Box> airframe{config_.body};
  airframe.insert(airframe.end(), config_.airframe_parts.begin(), config_.airframe_parts.end());
  if (config_.airframe_returns) airframe_range_.assign(size_t(R) * C, 0.0f);
  // Intrinsic calibration error: each beam's true direction, drawn once for this sensor.
  Rng calibration(config_.calibration_seed);
  PortableNormal offset(0.0, config_.calibration_error);
  if (config_.calibration_error > 0) cast_dirs_.resize(size_t(R) * C);
  for (int c = 0; c < C; ++c) {
    const double az = azimuth(c);
    for (int r = 0; r < R; ++r) {
      const double el = elevation(r);
      const Vec3 d = beam(el, az);
      const size_t i = size_t(c) * R + r;
      dirs_[i] = d.cast<float>();
      if (!cast_dirs_.empty()) {
        const double del = offset(calibration), daz = offset(calibration);  // fixed draw order
        cast_dirs_[i] = beam(el + del, az + daz).cast<float>();
      }
      if (!config_.mask_body) continue;
      // The airframe is fixed in the LiDAR frame, so which beams it blocks is
      // decided once here (slab test of the beam against each of its boxes).
      const Vec3 db = Rext * d;
      double nearest = -1.0;
      for (const Box& b : airframe) {
        const double t = ray_box(o, db, b, config_.max_range);
        if (t >= 0.0 && (nearest < 0.0 || t < nearest)) nearest = t;
      }
      masked_[i] = nearest >= 0.0 ? 1 : 0;
      if (!airframe_range_.empty()) airframe_range_[i] = float(std::max(nearest, 0.0));
    }
  }
}

bool LidarModel::artefacts_on() const {
  return config_.range_noise_per_m > 0 || config_.beam_divergence > 0 || config_.mixed_pixel_prob > 0 ||
         config_.detection_range > 0 || config_.airframe_returns;
}

double LidarModel::elevation(int ring) const {
  if (config_.rings == 1) return 0.5 * (config_.fov_down + config_.fov_up);
  return config_.fov_down + ring * (config_.fov_up - config_.fov_down) / (config_.rings - 1);
}

double LidarModel::azimuth(int column) const { return 2.0 * M_PI * column / config_.columns; }

double LidarModel::column_time(int column) const { return config_.period() * column / config_.columns; }

double LidarModel::airframe_range(int ring, int column) const {
  if (!masked(ring, column) || airframe_range_.empty()) return -1.0;
  return airframe_range_[size_t(column) * config_.rings + ring];
}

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
    : model_(&model), scan_(std::make_shared<Scan>()), noise_(0), artefacts_(0) {
  if (!std::isfinite(t_start)) throw std::invalid_argument("LidarModel::sweep: t_start is not finite");
  // The sweep's one draw seeds both streams.
  const uint64_t seed = rng();
  noise_ = NoiseStream(seed);
  artefacts_ = NoiseStream(seed ^ 0x6A09E667F3BCC909ull);
  if (model.config_.mixed_pixel_prob > 0) last_hit_.assign(size_t(model.config_.rings), PreviousHit{});
  t_start_ = t_start;
  const LidarConfig& c = model.config_;
  if (c.sweep_loss > 0) lost_ = artefacts_.uniform() < float(c.sweep_loss);

  scan_->seq = seq;
  scan_->stamp = t_start;
  // The host stamps the sweep, not the sensor's clock: the firing instants keep t_start.
  if (c.stamp_jitter > 0) scan_->stamp = t_start + c.stamp_jitter * double(artefacts_.normal());
  scan_->period = model.config_.period();
  // Every beam's return fits: the points never move while the sweep grows
  // (progress() hands out their address).
  scan_->points.reserve(size_t(model.config_.rings) * model.config_.columns);
}

void LidarModel::SweepInProgress::cast_before(const World& world, const PoseFn& lidar_pose_at, double t) {
  if (!lidar_pose_at) throw std::invalid_argument("LidarModel::sweep: no pose function");
  const LidarConfig& cfg = model_->config_;
  const int C = cfg.columns;
  for (; next_column_ < C; ++next_column_) {
    // The firing instant exactly as sweep() has always computed it.
    const double t_fire = t_start_ + double(float(model_->column_time(next_column_)));
    if (!(t_fire < t)) break;
    if (lost_) continue;
    if (cfg.packet_loss > 0 && next_column_ % LidarConfig::kColumnsPerPacket == 0)
      packet_lost_ = artefacts_.uniform() < float(cfg.packet_loss);
    if (packet_lost_) continue;
    const Iso3 T = lidar_pose_at(t_fire);
    if (!T.matrix().allFinite()) throw std::invalid_argument("LidarModel::sweep: pose function returned a non-finite pose");
    model_->fire_column(next_column_, world, T, t_start_, noise_, artefacts_, last_hit_, *scan_);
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

void LidarModel::airframe_column(int c, float tc, NoiseStream& artefacts, Scan& scan) const {
  const int R = config_.rings;
  for (int r = 0; r < R; ++r) {
    const size_t i = size_t(c) * R + r;
    if (!masked_[i]) continue;
    const float range = airframe_range_[i] + float(config_.range_noise) * artefacts.normal();
    if (range < float(config_.min_range) || range > float(config_.max_range)) continue;
    const Vec3f p = range * dirs_[i];
    LidarPoint lp;
    lp.x = p.x();
    lp.y = p.y();
    lp.z = p.z();
    lp.time = tc;
    lp.intensity = 65535.f;  // a prop or a leg a few decimetres away saturates the return
    lp.ring = uint16_t(r);
    lp.column = uint16_t(c);
    scan.points.push_back(lp);
  }
}

void LidarModel::glass_column(const std::vector<GlassSpec>& glass, const Vec3& origin, const Vec3f* dirs, int n,
                              NoiseStream& artefacts, float* ranges, float* cosi) const {
  for (const GlassSpec& g : glass) {
    const detail::OrientedBox pane(g.pane);
    const Box local_box{-pane.half, pane.half};  // the pane in its own frame
    const Vec3 o = pane.local(origin);
    // The pane's thinnest axis is its normal.
    int normal_axis = 0;
    for (int a = 1; a < 3; ++a)
      if (pane.half[a] < pane.half[normal_axis]) normal_axis = a;
    for (int k = 0; k < n; ++k) {
      const Vec3 dw = dirs[k].cast<double>();
      const Vec3 d(pane.c * dw.x() + pane.s * dw.y(), -pane.s * dw.x() + pane.c * dw.y(), dw.z());
      const double t0 = ray_box(o, d, local_box, std::isfinite(ranges[k]) ? double(ranges[k]) : config_.max_range);
      if (t0 <= 0.0) continue;  // missed, or the sensor is inside the pane
      // Most beams pass; a share returns from the glass itself.
      if (artefacts.uniform() < float(g.reflectance)) {
        ranges[k] = float(t0);
        cosi[k] = float(std::abs(d[normal_axis]));
      }
    }
  }
}

void LidarModel::smoke_column(const std::vector<SmokeSpec>& smoke, const Vec3f& origin, const Vec3f* dirs, int n,
                              NoiseStream& artefacts, float* ranges, float* cosi, float* transmission) const {
  const float max_r = float(config_.max_range);
  for (int k = 0; k < n; ++k) {
    const float end = std::isfinite(ranges[k]) ? ranges[k] : max_r;
    float early = INFINITY, optical = 0.f;
    for (const SmokeSpec& m : smoke) {
      float t_in = 0.f, t_out = 0.f;
      if (!ray_in_box(origin, dirs[k], m.region, end, &t_in, &t_out)) continue;
      optical += float(m.extinction) * (t_out - t_in);
      if (m.return_rate > 0) {
        // Exponentially distributed depth of the first early return in this stretch.
        const float depth = -std::log(1.f - artefacts.uniform()) / float(m.return_rate);
        if (t_in + depth < t_out) early = std::min(early, t_in + depth);
      }
    }
    transmission[k] = std::exp(-2.f * optical);
    if (std::isfinite(early)) {
      ranges[k] = early;
      cosi[k] = -1.f;  // marks a smoke return (no surface: no grazing loss, weak intensity)
      transmission[k] = 1.f;
    }
  }
}

void LidarModel::fire_column(int c, const World& world, const Iso3& T, double t_start, NoiseStream& noise,
                             NoiseStream& artefacts, std::vector<PreviousHit>& last_hit, Scan& scan) const {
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
  const std::vector<Vec3f>& cast = cast_dirs_.empty() ? dirs_ : cast_dirs_;
  for (int r = 0; r < R; ++r) {
    const size_t i = size_t(c) * R + r;
    if (masked_[i]) continue;
    world_dirs[n] = Rw * cast[i];
    ring_of[n++] = r;
  }
  if (config_.airframe_returns) airframe_column(c, tc, artefacts, scan);
  if (n == 0) return;
  // Cast a little past max_range so that noise can push a return either way.
  world.raycast_fan(T.translation(), world_dirs, n, 0.0f, max_r + 0.1f, t_start + tc, ranges, cosi);
  // Smoke: an early return from inside it replaces the beam's; the power
  // reaching a target behind it is attenuated (transmission[k]).
  float trans_stack[kStack];
  std::vector<float> trans_heap;
  float* transmission = trans_stack;
  if (R > kStack) trans_heap.resize(R), transmission = trans_heap.data();
  const std::vector<SmokeSpec>& smoke = world.spec().smoke;
  if (!smoke.empty()) smoke_column(smoke, T.translation().cast<float>(), world_dirs, n, artefacts, ranges, cosi,
                                   transmission);
  if (!world.spec().glass.empty()) glass_column(world.spec().glass, T.translation(), world_dirs, n, artefacts, ranges, cosi);
  const bool extra = artefacts_on();
  const float beam_divergence = float(config_.beam_divergence);
  // sqrt(reflectivity) folded in: the limit scales with sqrt(reflectivity * cos).
  const float detection_range = float(config_.detection_range * std::sqrt(config_.reflectivity));
  // Mixed pixels from the geometric ranges, before any noise: a beam whose
  // footprint straddles a depth edge returns somewhere in between.
  float mixed_stack[kStack];
  std::vector<float> mixed_heap;
  float* mixed = mixed_stack;
  if (R > kStack) mixed_heap.resize(R), mixed = mixed_heap.data();
  if (config_.mixed_pixel_prob > 0) {
    const float edge = float(config_.mixed_pixel_edge), prob = float(config_.mixed_pixel_prob);
    // A depth edge is a jump no continuous surface makes between two beams:
    // on a plane, beams d apart range about r d tan(i) apart, r and i (the
    // incidence) those of the farther beam, which is the more oblique one
    // (twice that allowed for the change of i between them). A floor seen
    // far off jumps metres from ring to ring without any edge in a
    // footprint; mixing there put points under the floor, the farther the
    // more, which pitched the odometry's map in a tunnel (docs/simulator.md).
    // At a silhouette the farther beam meets the background head-on: an edge.
    const float d_column = float(2 * M_PI / config_.columns);
    const float d_ring = R > 1 ? float((config_.fov_up - config_.fov_down) / (R - 1)) : 0.f;
    const auto is_edge = [&](int k, float other, float other_cosi, float step) {
      if (!std::isfinite(other)) return false;
      const bool farther = other > ranges[k];
      const float c = farther ? other_cosi : cosi[k];
      const float ci = c < 0.f ? 1.f : std::clamp(c, 0.05f, 1.f);  // a smoke return: no surface
      const float continuous = 2.f * std::max(other, ranges[k]) * step * std::sqrt(1.f - ci * ci) / ci;
      return std::abs(other - ranges[k]) > edge + continuous;
    };
    for (int k = 0; k < n; ++k) {
      mixed[k] = ranges[k];
      if (!std::isfinite(ranges[k])) continue;
      const int r = ring_of[k];
      float other = last_hit[size_t(r)].range;  // the previous column, same ring
      bool at_edge = is_edge(k, other, last_hit[size_t(r)].cosi, d_column);
      if (!at_edge && k + 1 < n && ring_of[k + 1] == r + 1) {
        other = ranges[k + 1];  // the next ring, same column
        at_edge = is_edge(k, other, cosi[k + 1], d_ring);
      }
      // Drawn at edges only: the stream is the artefacts' own, so the classic one stays put.
      if (at_edge && artefacts.uniform() < prob) mixed[k] = ranges[k] + artefacts.uniform() * (other - ranges[k]);
    }
    std::fill(last_hit.begin(), last_hit.end(), PreviousHit{});
    for (int k = 0; k < n; ++k) last_hit[size_t(ring_of[k])] = {ranges[k], cosi[k]};
  }
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(ranges[k])) continue;
    // Draw both numbers for every hit, so that changing one parameter does
    // not shift the random stream of all later points.
    const float u = noise.uniform();
    const float e = sigma * noise.normal();
    const bool smoke_return = cosi[k] < 0.f;  // no surface: no grazing loss, no footprint spread
    float p_drop = drop;
    if (!smoke_return && cosi[k] < grazing) p_drop += (1.f - drop) * (1.f - cosi[k] / grazing);
    if (u < p_drop) continue;
    float range = ranges[k] + e;
    if (!smoke.empty() && transmission[k] < 1.f) {
      // Attenuated: detected with the transmitted share of the power (or, with a detection
      // range, as if the range limit shrank by its square root).
      if (config_.detection_range <= 0 && artefacts.uniform() > transmission[k]) continue;
    }
    if (extra) {
      const float geometric = config_.mixed_pixel_prob > 0 ? mixed[k] : ranges[k];
      const float c_inc = smoke_return ? 1.f : std::clamp(cosi[k], 0.05f, 1.f);  // a unit dot product can be 1 + eps
      // Range noise growing with range, and the footprint's spread on an oblique surface:
      // one Gaussian of the summed variance, on the classic stream's draw (no extra draw).
      const float grow = float(config_.range_noise_per_m) * geometric;
      const float foot = 0.5f * geometric * beam_divergence * std::sqrt(1.f - c_inc * c_inc) / c_inc;
      const float unit = sigma > 0 ? e / sigma : artefacts.normal();  // no base noise: a draw of its own
      range = geometric + unit * std::sqrt(sigma * sigma + grow * grow + foot * foot);
      if (config_.detection_range > 0) {
        // Detection fades out around a range that shrinks with the returned energy.
        const float power = smoke.empty() ? 1.f : transmission[k];
        const float q = geometric / (detection_range * std::sqrt(c_inc * power)), q2 = q * q, q4 = q2 * q2,
                    q8 = q4 * q4;
        if (q8 > 1e-4f && artefacts.uniform() > 1.f / (1.f + q8)) continue;  // closer: detected
      }
    }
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
    if (smoke_return) lp.intensity = 20.f;  // weak and diffuse
    lp.ring = uint16_t(r);
    lp.column = uint16_t(c);
    scan.points.push_back(lp);
  }
}

}  // namespace kestrel::sim
