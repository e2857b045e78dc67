#include "kestrel/sim/world.hpp"

#include <embree3/rtcore.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include "geometry.hpp"
#include "kestrel/sim/world_io.hpp"

namespace kestrel::sim {
namespace {

using detail::kInf;

/// One Embree device for the process: creating one costs milliseconds and a
/// thread pool. One build thread keeps builds deterministic and leaves the
/// team's cores alone; tracing runs on the caller's thread anyway.
RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("threads=1");
    if (!d) throw std::runtime_error("Embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return d;
  }();
  return device;
}

void check_device(const char* what) {
  const RTCError e = rtcGetDeviceError(shared_device());
  if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree error ") + std::to_string(e) + " in " + what);
}

// Static cylinders as exact Embree user geometry (a tessellated one would make
// ray-cylinder ranges depend on the facet count).
struct CylinderSet {
  std::vector<CylinderSpec> cyl;
};

void cylinder_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* set = static_cast<const CylinderSet*>(args->geometryUserPtr);
  const CylinderSpec& c = set->cyl[args->primID];
  RTCBounds* b = args->bounds_o;
  b->lower_x = float(c.base.x() - c.radius);
  b->lower_y = float(c.base.y() - c.radius);
  b->lower_z = float(c.base.z());
  b->upper_x = float(c.base.x() + c.radius);
  b->upper_y = float(c.base.y() + c.radius);
  b->upper_z = float(c.base.z() + c.height);
}

void cylinder_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* set = static_cast<const CylinderSet*>(args->geometryUserPtr);
  const CylinderSpec& c = set->cyl[args->primID];
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    const Vec3 o(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    Vec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    const double dn = d.norm();
    d /= dn;  // ray t is in units of the (unit, but float) direction
    double s;
    Vec3 n;
    const double tmin = RTCRayN_tnear(ray, args->N, i) * dn, tmax = RTCRayN_tfar(ray, args->N, i) * dn;
    if (!detail::intersect_cylinder(o, d, c.base, c.radius, c.height, tmin, tmax, &s, &n)) continue;
    RTCRayN_tfar(ray, args->N, i) = float(s / dn);
    RTCHitN_Ng_x(hit, args->N, i) = float(n.x());
    RTCHitN_Ng_y(hit, args->N, i) = float(n.y());
    RTCHitN_Ng_z(hit, args->N, i) = float(n.z());
    RTCHitN_u(hit, args->N, i) = 0.f;
    RTCHitN_v(hit, args->N, i) = 0.f;
    RTCHitN_primID(hit, args->N, i) = args->primID;
    RTCHitN_geomID(hit, args->N, i) = args->geomID;
    RTCHitN_instID(hit, args->N, i, 0) = RTC_INVALID_GEOMETRY_ID;
  }
}

void append_box_triangles(const BoxSpec& spec, std::vector<float>* v, std::vector<unsigned>* idx) {
  const detail::OrientedBox b(spec);
  const unsigned base = unsigned(v->size() / 3);
  for (int k = 0; k < 8; ++k) {
    const Vec3 q((k & 1 ? 1 : -1) * b.half.x(), (k & 2 ? 1 : -1) * b.half.y(), (k & 4 ? 1 : -1) * b.half.z());
    const Vec3 p = b.world(q);
    v->insert(v->end(), {float(p.x()), float(p.y()), float(p.z())});
  }
  // Two triangles per face; corner k has bits (x, y, z).
  static const unsigned faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    idx->insert(idx->end(), {base + f[0], base + f[1], base + f[2], base + f[0], base + f[2], base + f[3]});
  }
}

struct MeshQuery {
  const std::vector<MeshSpec>* meshes;
  const std::vector<unsigned>* geom_to_mesh;
  double best;
  DistanceTo what;
};

bool mesh_point_query(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<MeshQuery*>(args->userPtr);
  const MeshSpec& m = (*q->meshes)[(*q->geom_to_mesh)[args->geomID]];
  // Terrain is ground: not an obstacle to NotGround, the only thing to Terrain.
  if ((q->what == DistanceTo::NotGround && m.ground) || (q->what == DistanceTo::Terrain && !m.ground)) return false;
  const Eigen::Vector3i& tri = m.triangles[args->primID];
  const Vec3 p(args->query->x, args->query->y, args->query->z);
  const Vec3 c = detail::closest_point_on_triangle(p, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]);
  const double d = (c - p).norm();
  if (d < q->best) {
    q->best = d;
    args->query->radius = float(d);
    return true;  // the search radius shrank
  }
  return false;
}

}  // namespace

struct World::Impl {
  RTCScene scene = nullptr;       ///< everything static
  RTCScene mesh_scene = nullptr;  ///< meshes only, for closest-point queries
  RTCScene terrain_scene = nullptr;  ///< ground meshes only, for the height under the vehicle
  unsigned cylinder_geom = RTC_INVALID_GEOMETRY_ID;
  unsigned terrain_geom = RTC_INVALID_GEOMETRY_ID;  ///< the ground meshes in `scene`
  size_t triangles = 0;
  CylinderSet cylinders;
  std::vector<detail::OrientedBox> boxes;  ///< boxes and wall pieces
  std::vector<unsigned> geom_to_mesh;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (mesh_scene) rtcReleaseScene(mesh_scene);
    if (terrain_scene) rtcReleaseScene(terrain_scene);
  }
};

namespace {

RTCGeometry make_triangles(const std::vector<float>& v, const std::vector<unsigned>& idx) {
  RTCGeometry g = rtcNewGeometry(shared_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), v.size() / 3));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), idx.size() / 3));
  if (!vb || !ib) throw std::runtime_error("Embree: cannot allocate geometry buffers");
  std::copy(v.begin(), v.end(), vb);
  std::copy(idx.begin(), idx.end(), ib);
  rtcCommitGeometry(g);
  return g;
}

/// One ray for rtcIntersect1, nothing hit yet.
RTCRayHit single_ray(const Vec3& origin, const Vec3& dir, double tnear, double tfar) {
  RTCRayHit rh;
  rh.ray.org_x = float(origin.x());
  rh.ray.org_y = float(origin.y());
  rh.ray.org_z = float(origin.z());
  rh.ray.dir_x = float(dir.x());
  rh.ray.dir_y = float(dir.y());
  rh.ray.dir_z = float(dir.z());
  rh.ray.tnear = float(tnear);
  rh.ray.tfar = float(tfar);
  rh.ray.time = 0.f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

void mesh_arrays(const MeshSpec& m, std::vector<float>* v, std::vector<unsigned>* idx) {
  const unsigned base = unsigned(v->size() / 3);
  for (const Vec3& p : m.vertices) v->insert(v->end(), {float(p.x()), float(p.y()), float(p.z())});
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || size_t(t[k]) >= m.vertices.size())
        throw std::invalid_argument("mesh '" + m.file + "': triangle index " + std::to_string(t[k]) + " out of range");
      idx->push_back(base + unsigned(t[k]));
    }
  }
}

}  // namespace

World::World(WorldSpec spec) : spec_(std::move(spec)), impl_(std::make_unique<Impl>()) {
  validate(spec_);
  Impl& m = *impl_;
  std::vector<BoxSpec> all_boxes = spec_.boxes;
  for (size_t i = 0; i < spec_.walls.size(); ++i) {
    try {
      const auto pieces = wall_boxes(spec_.walls[i]);
      all_boxes.insert(all_boxes.end(), pieces.begin(), pieces.end());
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("world '" + spec_.name + "': wall " + std::to_string(i) + ": " + e.what());
    }
  }
  std::vector<float> v;
  std::vector<unsigned> idx;
  for (const BoxSpec& b : all_boxes) {
    append_box_triangles(b, &v, &idx);
    m.boxes.emplace_back(b);
  }
  std::vector<float> tv;  // terrain: its own geometry, so that a hit on it is a ground hit
  std::vector<unsigned> tidx;
  for (const MeshSpec& mesh : spec_.meshes) {
    if (mesh.ground) mesh_arrays(mesh, &tv, &tidx);
    else mesh_arrays(mesh, &v, &idx);
  }
  m.triangles = (idx.size() + tidx.size()) / 3;

  RTCDevice dev = shared_device();
  m.scene = rtcNewScene(dev);
  // Robust traversal: a ray through a box edge must not slip between its faces.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  if (!idx.empty()) {
    RTCGeometry g = make_triangles(v, idx);
    rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
  }
  if (!tidx.empty()) {
    RTCGeometry g = make_triangles(tv, tidx);
    m.terrain_geom = rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
    m.terrain_scene = rtcNewScene(dev);
    RTCGeometry gt = make_triangles(tv, tidx);
    rtcAttachGeometry(m.terrain_scene, gt);
    rtcReleaseGeometry(gt);
    rtcCommitScene(m.terrain_scene);
  }
  m.cylinders.cyl = spec_.cylinders;
  if (!m.cylinders.cyl.empty()) {
    RTCGeometry g = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, unsigned(m.cylinders.cyl.size()));
    rtcSetGeometryUserData(g, &m.cylinders);
    rtcSetGeometryBoundsFunction(g, cylinder_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, cylinder_intersect);
    rtcCommitGeometry(g);
    m.cylinder_geom = rtcAttachGeometry(m.scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(m.scene);
  check_device("building the world scene");

  if (!spec_.meshes.empty()) {
    m.mesh_scene = rtcNewScene(dev);
    for (size_t i = 0; i < spec_.meshes.size(); ++i) {
      std::vector<float> mv;
      std::vector<unsigned> mi;
      mesh_arrays(spec_.meshes[i], &mv, &mi);
      if (mi.empty()) continue;
      RTCGeometry g = make_triangles(mv, mi);
      const unsigned id = rtcAttachGeometry(m.mesh_scene, g);
      rtcReleaseGeometry(g);
      if (m.geom_to_mesh.size() <= id) m.geom_to_mesh.resize(id + 1);
      m.geom_to_mesh[id] = unsigned(i);
    }
    rtcCommitScene(m.mesh_scene);
    check_device("building the mesh distance scene");
  }
}

World::~World() = default;

std::shared_ptr<const World> World::load(const std::string& yaml_path) {
  return std::make_shared<const World>(load_world_spec(yaml_path));
}

size_t World::triangle_count() const { return impl_->triangles; }

std::vector<Vec3> World::actor_positions(double t) const {
  std::vector<Vec3> out;
  out.reserve(spec_.actors.size());
  for (const ActorSpec& a : spec_.actors) out.push_back(a.position_at(t));
  return out;
}

std::optional<RayHit> World::raycast(const Vec3& origin, const Vec3& dir, double max_range, double t,
                                     double min_range) const {
  if (!origin.allFinite() || !dir.allFinite() || std::abs(dir.norm() - 1.0) > 1e-6)
    throw std::invalid_argument("World::raycast: origin must be finite and dir a unit vector");
  if (!(max_range > min_range) || min_range < 0)
    throw std::invalid_argument("World::raycast: need 0 <= min_range < max_range");
  std::optional<RayHit> best;
  double tmax = max_range;
  if (spec_.has_ground && dir.z() < 0 && origin.z() > spec_.ground_z) {
    const double s = (spec_.ground_z - origin.z()) / dir.z();
    if (s > min_range && s <= tmax) {
      tmax = s;
      best = RayHit{s, Vec3::UnitZ(), HitKind::Ground};
    }
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = single_ray(origin, dir, min_range, tmax);
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    tmax = rh.ray.tfar;
    Vec3 n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    n.normalize();
    if (n.dot(dir) > 0) n = -n;
    best = RayHit{tmax, n, rh.hit.geomID == impl_->terrain_geom ? HitKind::Ground : HitKind::Static};
  }
  for (const ActorSpec& a : spec_.actors) {
    double s;
    Vec3 n;
    if (detail::intersect_cylinder(origin, dir, a.position_at(t), a.radius, a.height, min_range, tmax, &s, &n)) {
      tmax = s;
      best = RayHit{s, n, HitKind::Actor};
    }
  }
  return best;
}

void World::raycast_fan(const Vec3& origin, const Vec3f* dirs, int n, float min_range, float max_range, double t,
                        float* ranges, float* cos_incidence) const {
  if (n < 0 || (n > 0 && (!dirs || !ranges)) || !origin.allFinite())
    throw std::invalid_argument("World::raycast_fan: needs n >= 0, dirs and ranges arrays and a finite origin");
  // Where the actors are at this column's time; no allocation per column for
  // the usual handful of actors.
  constexpr size_t kFew = 8;
  Vec3 few[kFew];
  std::vector<Vec3> many;
  const size_t n_actors = spec_.actors.size();
  Vec3* actors = few;
  if (n_actors > kFew) {
    many.resize(n_actors);
    actors = many.data();
  }
  for (size_t k = 0; k < n_actors; ++k) actors[k] = spec_.actors[k].position_at(t);
  // A LiDAR column's rays lie in one plane through the origin: an actor whose
  // bounding sphere is off that plane (or out of range) cannot be hit by any
  // of them, and its per-ray test is skipped. The plane is checked, not
  // assumed: rays out of it by up to `off` (rad) widen the margin; a fan that
  // is no plane keeps every test.
  uint8_t skip_few[kFew];
  std::vector<uint8_t> skip_many;
  uint8_t* skip = skip_few;
  if (n_actors > kFew) {
    skip_many.resize(n_actors);
    skip = skip_many.data();
  }
  for (size_t k = 0; k < n_actors; ++k) skip[k] = 0;
  if (n_actors > 0 && n >= 2) {
    const Vec3 d0 = dirs[0].cast<double>(), d1 = dirs[n - 1].cast<double>();
    Vec3 normal = d0.cross(d1);
    const double len = normal.norm();
    if (len > 1e-3) {
      normal /= len;
      double off = 0.0;
      for (int i = 0; i < n; ++i) off = std::max(off, std::abs(normal.dot(dirs[i].cast<double>())));
      off += 1e-6;  // the float directions' rounding
      if (off < 0.01) {
        for (size_t k = 0; k < n_actors; ++k) {
          const ActorSpec& a = spec_.actors[k];
          const Vec3 c = actors[k] + Vec3(0, 0, 0.5 * a.height);  // the cylinder's middle
          const double R = std::hypot(a.radius, 0.5 * a.height) + 1e-3;
          const double dist = (c - origin).norm();
          skip[k] = dist - R > max_range || std::abs(normal.dot(c - origin)) > R + off * (dist + R) ? 1 : 0;
        }
      }
    }
  }
  const bool ground = spec_.has_ground && origin.z() > spec_.ground_z;
  const float gz = float(spec_.ground_z - origin.z());
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // one origin, neighbouring directions
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (int b = 0; b < n; b += 16) {
    const int m = std::min(16, n - b);
    for (int i = 0; i < 16; ++i) {
      valid[i] = i < m ? -1 : 0;
      const Vec3f& d = dirs[b + std::min(i, m - 1)];
      float tfar = max_range;
      if (ground && d.z() < 0) tfar = std::min(tfar, gz / d.z());
      rh.ray.org_x[i] = float(origin.x());
      rh.ray.org_y[i] = float(origin.y());
      rh.ray.org_z[i] = float(origin.z());
      rh.ray.dir_x[i] = d.x();
      rh.ray.dir_y[i] = d.y();
      rh.ray.dir_z[i] = d.z();
      rh.ray.tnear[i] = min_range;
      rh.ray.tfar[i] = tfar;
      rh.ray.time[i] = 0.f;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = unsigned(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &rh);
    for (int i = 0; i < m; ++i) {
      const Vec3f& d = dirs[b + i];
      float r = rh.ray.tfar[i];
      float cosi;
      if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) {
        const Vec3f ng(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
        cosi = std::abs(ng.dot(d)) / ng.norm();
      } else if (ground && d.z() < 0 && r < max_range) {
        cosi = -d.z();
      } else {
        r = std::numeric_limits<float>::infinity();
        cosi = 0.f;
      }
      if (r < min_range) {  // the ground closer than the sensor can see
        r = std::numeric_limits<float>::infinity();
        cosi = 0.f;
      }
      if (n_actors > 0) {
        const Vec3 dd = d.cast<double>();
        double s;
        Vec3 nn;
        for (size_t k = 0; k < n_actors; ++k) {
          if (skip[k]) continue;
          const ActorSpec& a = spec_.actors[k];
          const double lim = std::isfinite(r) ? double(r) : double(max_range);
          if (detail::intersect_cylinder(origin, dd, actors[k], a.radius, a.height, min_range, lim, &s, &nn)) {
            r = float(s);
            cosi = float(std::abs(nn.dot(dd)));
          }
        }
      }
      ranges[b + i] = r;
      if (cos_incidence) cos_incidence[b + i] = cosi;
    }
  }
}

double World::distance(const Vec3& p, double t, DistanceTo what, double within) const {
  if (!p.allFinite()) throw std::invalid_argument("World::distance: point is not finite");
  double best = within;
  if (spec_.has_ground && what == DistanceTo::Everything) best = std::min(best, std::max(p.z() - spec_.ground_z, 0.0));
  if (what == DistanceTo::Terrain) return impl_->terrain_scene ? mesh_distance(p, what, best) : within;
  for (const detail::OrientedBox& b : impl_->boxes) {
    // Cheap reject by the bounding sphere before the exact test.
    if ((p - b.center).norm() - b.bound_radius >= best) continue;
    best = std::min(best, b.distance(p));
  }
  for (const CylinderSpec& c : spec_.cylinders) best = std::min(best, detail::cylinder_distance(p, c.base, c.radius, c.height));
  // Glass is solid to the vehicle though the LiDAR sees through it.
  for (const GlassSpec& g : spec_.glass) best = std::min(best, detail::OrientedBox(g.pane).distance(p));
  for (const ActorSpec& a : spec_.actors)
    best = std::min(best, detail::cylinder_distance(p, a.position_at(t), a.radius, a.height));
  if (impl_->mesh_scene) best = std::min(best, mesh_distance(p, what, best));
  return best;
}

double World::mesh_distance(const Vec3& p, DistanceTo what, double within) const {
  MeshQuery q{&spec_.meshes, &impl_->geom_to_mesh, std::isfinite(within) ? within : 1e6, what};
  RTCPointQuery pq;
  pq.x = float(p.x());
  pq.y = float(p.y());
  pq.z = float(p.z());
  pq.time = 0.f;
  pq.radius = float(q.best);
  RTCPointQueryContext pctx;
  rtcInitPointQueryContext(&pctx);
  rtcPointQuery(impl_->mesh_scene, &pq, &pctx, mesh_point_query, &q);
  return q.best >= 1e6 ? kInf : q.best;
}

double World::ground_height(double x, double y) const {
  if (!impl_->terrain_scene) return spec_.ground_z;
  // Straight down onto the terrain from above the world.
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh = single_ray(Vec3(x, y, spec_.bounds.max.z() + 1.0), -Vec3::UnitZ(), 0.0, kInf);
  rtcIntersect1(impl_->terrain_scene, &ctx, &rh);
  const double terrain = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -kInf : spec_.bounds.max.z() + 1.0 - rh.ray.tfar;
  return spec_.has_ground ? std::max(terrain, spec_.ground_z) : (std::isfinite(terrain) ? terrain : spec_.ground_z);
}

}  // namespace kestrel::sim
