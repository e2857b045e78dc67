#include "kestrel/mapping/octomap_mapper.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <octomap/OcTree.h>

namespace kestrel {
namespace mapping {
namespace {

std::string fmt(const Vec3& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + ")";
}

bool in_unit_interval(double p) { return p > 0.0 && p < 1.0; }

}  // namespace

void OctoMapConfig::validate() const {
  auto fail = [](const std::string& msg) { throw std::invalid_argument("octomap config: " + msg); };
  if (!(resolution >= 0.01 && resolution <= 10.0)) fail("resolution must be in [0.01, 10] m, got " + std::to_string(resolution));
  if (!(max_range > 0.0 && std::isfinite(max_range))) fail("max_range must be positive, got " + std::to_string(max_range));
  if (!extent.allFinite() || (extent.array() < resolution).any()) fail("extent (map_extent) must be at least one voxel (resolution), got " + fmt(extent));
  if (!in_unit_interval(prob_hit) || prob_hit <= 0.5) fail("prob_hit must be in (0.5, 1), got " + std::to_string(prob_hit));
  if (!in_unit_interval(prob_miss) || prob_miss >= 0.5) fail("prob_miss must be in (0, 0.5), got " + std::to_string(prob_miss));
  if (!in_unit_interval(clamp_min) || !in_unit_interval(clamp_max) || clamp_min >= clamp_max)
    fail("need 0 < clamp_min < clamp_max < 1, got " + std::to_string(clamp_min) + ", " + std::to_string(clamp_max));
  if (!(occupancy_threshold > clamp_min && occupancy_threshold < clamp_max))
    fail("occupancy_threshold must lie between the clamping bounds, got " + std::to_string(occupancy_threshold));
}

OctoMapMapper::OctoMapMapper(const OctoMapConfig& config) : cfg_(config) {
  cfg_.validate();
  tree_ = std::make_unique<octomap::OcTree>(cfg_.resolution);
  tree_->setProbHit(cfg_.prob_hit);
  tree_->setProbMiss(cfg_.prob_miss);
  tree_->setClampingThresMin(cfg_.clamp_min);
  tree_->setClampingThresMax(cfg_.clamp_max);
  tree_->setOccupancyThres(cfg_.occupancy_threshold);
}

OctoMapMapper::~OctoMapMapper() = default;

void OctoMapMapper::insert(const Vec3& origin, const std::vector<Vec3f>& points) {
  if (!origin.allFinite()) throw std::invalid_argument("octomap: sensor origin is not finite " + fmt(origin));
  // OctoMap keys are 16 bit: the tree spans +-32768 voxels around the map origin.
  const double limit = 32000.0 * cfg_.resolution - cfg_.max_range;
  if (origin.cwiseAbs().maxCoeff() > limit)
    throw std::invalid_argument("octomap: sensor origin " + fmt(origin) + " is outside the tree (+-" +
                                std::to_string(limit) + " m)");
  if (points.empty()) throw std::invalid_argument("octomap: empty scan (no points)");
  octomap::Pointcloud cloud;
  cloud.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3f& p = points[i];
    if (!p.allFinite())
      throw std::invalid_argument("octomap: point " + std::to_string(i) + " of the scan is not finite " +
                                  fmt(p.cast<double>()));
    // With discretize, every point is first mapped to a 16-bit key, which
    // wraps for far points; maxrange truncates their rays anyway, so pulling
    // them in along the beam changes nothing else.
    const Vec3 d = p.cast<double>() - origin;
    const double r = d.norm();
    const Vec3 q = r > 2.0 * cfg_.max_range ? Vec3(origin + d * (2.0 * cfg_.max_range / r)) : p.cast<double>();
    cloud.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
  }
  tree_->insertPointCloud(cloud, octomap::point3d(origin.x(), origin.y(), origin.z()), cfg_.max_range, false,
                          cfg_.discretize);
  last_origin_ = origin;
}

Box OctoMapMapper::region() const {
  Box b;
  b.min = last_origin_ - 0.5 * cfg_.extent;
  b.max = last_origin_ + 0.5 * cfg_.extent;
  return b;
}

std::vector<Vec3f> OctoMapMapper::occupied_centres() const {
  std::vector<Vec3f> out;
  const Box b = region();
  const octomap::point3d lo(b.min.x(), b.min.y(), b.min.z()), hi(b.max.x(), b.max.y(), b.max.z());
  const double res = cfg_.resolution;
  for (auto it = tree_->begin_leafs_bbx(lo, hi), end = tree_->end_leafs_bbx(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    // A pruned leaf stands for (size / res)^3 voxels; report each inside the region.
    const int n = static_cast<int>(std::lround(size / res));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Vec3 p(c.x() - 0.5 * size + (i + 0.5) * res, c.y() - 0.5 * size + (j + 0.5) * res,
                       c.z() - 0.5 * size + (k + 0.5) * res);
          if (b.contains(p)) out.push_back(p.cast<float>());
        }
  }
  return out;
}

OctoOccupancy OctoMapMapper::state(const Eigen::Vector3i& key) const {
  const Vec3 c = (key.cast<double>().array() + 0.5) * cfg_.resolution;
  const octomap::OcTreeNode* node = tree_->search(c.x(), c.y(), c.z());
  if (!node) return OctoOccupancy::Unknown;
  return tree_->isNodeOccupied(node) ? OctoOccupancy::Occupied : OctoOccupancy::Free;
}

size_t OctoMapMapper::memory_bytes() const { return tree_->memoryUsage(); }
size_t OctoMapMapper::leaf_count() const { return tree_->getNumLeafNodes(); }
bool OctoMapMapper::write_binary(const std::string& path) const { return tree_->writeBinaryConst(path); }

}  // namespace mapping
}  // namespace kestrel
