#include "kestrel/obstacle_map.hpp"

#include <nanoflann.hpp>

namespace kestrel {
namespace {

// nanoflann's dataset adaptor over the centre array.
struct CentreCloud {
  const std::vector<Vec3f>* pts;
  size_t kdtree_get_point_count() const { return pts->size(); }
  float kdtree_get_pt(size_t i, size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CentreCloud>, CentreCloud, 3,
                                                 uint32_t>;

class KdTreeObstacleMap final : public ObstacleMap {
 public:
  KdTreeObstacleMap(std::vector<Vec3f> centres, double resolution, double stamp)
      : centres_(std::move(centres)), cloud_{&centres_}, resolution_(resolution), stamp_(stamp),
        tree_(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    if (!centres_.empty()) tree_.buildIndex();
  }

  double distance(const Vec3& p) const override {
    Vec3 c;
    double d;
    return nearest(p, &c, &d) ? d : std::numeric_limits<double>::infinity();
  }

  bool nearest(const Vec3& p, Vec3* centre, double* dist) const override {
    if (centres_.empty()) return false;
    const float q[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    uint32_t idx = 0;
    float d2 = 0;
    nanoflann::KNNResultSet<float, uint32_t> result(1);
    result.init(&idx, &d2);
    tree_.findNeighbors(result, q, nanoflann::SearchParams(0, 0.0f, false));
    *centre = centres_[idx].cast<double>();
    *dist = (p - *centre).norm();
    return true;
  }

  const std::vector<Vec3f>& centres() const override { return centres_; }
  double resolution() const override { return resolution_; }
  double stamp() const override { return stamp_; }

 private:
  std::vector<Vec3f> centres_;
  CentreCloud cloud_;
  double resolution_;
  double stamp_;
  Tree tree_;
};

}  // namespace

ObstacleMapPtr make_kdtree_obstacle_map(std::vector<Vec3f> centres, double resolution, double stamp) {
  return std::make_shared<KdTreeObstacleMap>(std::move(centres), resolution, stamp);
}

ObstacleMapPtr make_empty_obstacle_map(double resolution) { return make_kdtree_obstacle_map({}, resolution, 0.0); }

}  // namespace kestrel
