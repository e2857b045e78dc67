// World YAML reading and writing. Strict: an unknown key, a wrong type or a
// missing required field is an error naming the file and line, so that a typo
// in a world never silently becomes an empty yard.
#include "kestrel/sim/world_io.hpp"

#include "kestrel/sim/world_generator.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace kestrel::sim {
namespace {

class Reader {
 public:
  Reader(std::string source, std::string base_dir) : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const YAML::Mark m = n.Mark();
    std::ostringstream os;
    os << source_;
    if (m.line >= 0) os << ":" << m.line + 1;
    os << ": " << what;
    throw WorldFileError(os.str());
  }

  /// A scalar as text. yaml-cpp's as<std::string>() throws its own "bad
  /// conversion" for a map or list, which named neither the file nor the key
  /// (found by fuzzing: `name: {kind: rooms}`).
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + " must be a name, not a " + (n.IsMap() ? "map" : n.IsSequence() ? "list" : "null"));
    return n.Scalar();
  }

  void only_keys(const YAML::Node& n, const std::string& ctx, std::initializer_list<const char*> keys) const {
    if (!n.IsMap()) fail(n, ctx + " must be a map");
    const std::set<std::string> ok(keys.begin(), keys.end());
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = text(kv.first, "a key in " + ctx);
      if (!seen.insert(k).second) fail(kv.first, "duplicate key '" + k + "' in " + ctx);
      if (!ok.count(k)) {
        std::string list;
        for (const char* s : keys) list += std::string(list.empty() ? "" : ", ") + s;
        fail(kv.first, "unknown key '" + k + "' in " + ctx + " (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& parent, const char* key, const std::string& ctx, std::optional<double> def = {}) const {
    const YAML::Node n = parent[key];
    if (!n) {
      if (def) return *def;
      fail(parent, ctx + " needs '" + key + "'");
    }
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, ctx + "." + key + " must be a number");
    }
    if (!std::isfinite(v)) fail(n, ctx + "." + key + " must be finite");
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const YAML::Node& parent, const char* key, const std::string& ctx,
                                  std::optional<Eigen::Matrix<double, N, 1>> def = {}) const {
    const YAML::Node n = parent[key];
    if (!n) {
      if (def) return *def;
      fail(parent, ctx + " needs '" + key + "'");
    }
    if (!n.IsSequence() || n.size() != N) fail(n, ctx + "." + key + " must be a list of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(n[i], ctx + "." + key + "[" + std::to_string(i) + "] must be a number");
      }
      if (!std::isfinite(v[i])) fail(n[i], ctx + "." + key + " must be finite");
    }
    return v;
  }

  double positive(const YAML::Node& parent, const char* key, const std::string& ctx, std::optional<double> def = {}) const {
    const double v = number(parent, key, ctx, def);
    if (!(v > 0)) fail(parent[key] ? parent[key] : parent, ctx + "." + key + " must be > 0");
    return v;
  }

  Pose pose(const YAML::Node& n, const std::string& ctx) const {
    only_keys(n, ctx, {"position", "yaw"});
    Pose p;
    p.position = vec<3>(n, "position", ctx);
    p.orientation = Quat(Eigen::AngleAxisd(number(n, "yaw", ctx, 0.0), Vec3::UnitZ()));
    return p;
  }

  BoxSpec box(const YAML::Node& n) const {
    only_keys(n, "box", {"center", "size", "yaw"});
    BoxSpec b;
    b.center = vec<3>(n, "center", "box");
    b.size = vec<3>(n, "size", "box");
    if (!(b.size.array() > 0).all()) fail(n["size"], "box.size must be positive on every axis");
    b.yaw = number(n, "yaw", "box", 0.0);
    return b;
  }

  SmokeSpec smoke(const YAML::Node& n) const {
    only_keys(n, "smoke", {"min", "max", "return_rate", "extinction"});
    SmokeSpec m;
    m.region.min = vec<3>(n, "min", "smoke");
    m.region.max = vec<3>(n, "max", "smoke");
    if (!(m.region.min.array() < m.region.max.array()).all()) fail(n, "smoke.min must be below smoke.max");
    m.return_rate = number(n, "return_rate", "smoke", m.return_rate);
    m.extinction = number(n, "extinction", "smoke", m.extinction);
    if (!(m.return_rate >= 0) || !(m.extinction >= 0)) fail(n, "smoke.return_rate and smoke.extinction must be >= 0");
    return m;
  }

  GlassSpec glass(const YAML::Node& n) const {
    only_keys(n, "glass", {"center", "size", "yaw", "reflectance"});
    GlassSpec g;
    g.pane.center = vec<3>(n, "center", "glass");
    g.pane.size = vec<3>(n, "size", "glass");
    if (!(g.pane.size.array() > 0).all()) fail(n["size"], "glass.size must be positive on every axis");
    g.pane.yaw = number(n, "yaw", "glass", 0.0);
    g.reflectance = number(n, "reflectance", "glass", g.reflectance);
    if (!(g.reflectance >= 0 && g.reflectance <= 1)) fail(n, "glass.reflectance must be in [0, 1]");
    return g;
  }

  CylinderSpec cylinder(const YAML::Node& n) const {
    only_keys(n, "cylinder", {"base", "radius", "height"});
    CylinderSpec c;
    c.base = vec<3>(n, "base", "cylinder");
    c.radius = positive(n, "radius", "cylinder");
    c.height = positive(n, "height", "cylinder");
    return c;
  }

  WallSpec wall(const YAML::Node& n) const {
    only_keys(n, "wall", {"from", "to", "base", "height", "thickness", "openings"});
    WallSpec w;
    w.from = vec<2>(n, "from", "wall");
    w.to = vec<2>(n, "to", "wall");
    w.base = number(n, "base", "wall", 0.0);
    w.height = positive(n, "height", "wall");
    w.thickness = positive(n, "thickness", "wall", 0.2);
    if (const YAML::Node ops = n["openings"]) {
      if (!ops.IsSequence()) fail(ops, "wall.openings must be a list");
      for (const YAML::Node& o : ops) {
        only_keys(o, "wall opening", {"offset", "width", "bottom", "top"});
        WallOpening op;
        op.offset = number(o, "offset", "wall opening");
        op.width = positive(o, "width", "wall opening");
        op.bottom = number(o, "bottom", "wall opening", 0.0);
        op.top = number(o, "top", "wall opening");
        w.openings.push_back(op);
      }
    }
    try {
      wall_boxes(w);  // checks that the openings fit, so the error can name this line
    } catch (const std::invalid_argument& e) {
      fail(n, std::string("wall: ") + e.what());
    }
    return w;
  }

  MeshSpec mesh(const YAML::Node& n) const {
    only_keys(n, "mesh", {"file", "position", "yaw", "scale"});
    if (!n["file"]) fail(n, "mesh needs 'file'");
    std::filesystem::path file = text(n["file"], "mesh.file");
    if (file.is_relative()) file = std::filesystem::path(base_dir_) / file;
    MeshSpec m;
    try {
      m = load_mesh(file.string());
    } catch (const std::invalid_argument& e) {
      fail(n["file"], e.what());
    }
    const Vec3 t = vec<3>(n, "position", "mesh", Vec3::Zero());
    const double scale = positive(n, "scale", "mesh", 1.0);
    const Eigen::AngleAxisd R(number(n, "yaw", "mesh", 0.0), Vec3::UnitZ());
    for (Vec3& v : m.vertices) v = t + R * (scale * v);
    return m;
  }

  ActorSpec actor(const YAML::Node& n) const {
    only_keys(n, "actor", {"name", "radius", "height", "waypoints"});
    ActorSpec a;
    a.name = n["name"] ? text(n["name"], "actor.name") : "actor";
    a.radius = positive(n, "radius", "actor", 0.3);
    a.height = positive(n, "height", "actor", 1.8);
    const YAML::Node wps = n["waypoints"];
    if (!wps || !wps.IsSequence() || wps.size() == 0) fail(n, "actor '" + a.name + "' needs a non-empty list 'waypoints'");
    for (const YAML::Node& w : wps) {
      only_keys(w, "actor waypoint", {"t", "position"});
      ActorWaypoint wp;
      wp.t = number(w, "t", "actor waypoint");
      wp.position = vec<3>(w, "position", "actor waypoint");
      if (!a.waypoints.empty() && !(wp.t > a.waypoints.back().t))
        fail(w, "actor '" + a.name + "': waypoint times must increase");
      a.waypoints.push_back(wp);
    }
    return a;
  }

  /// `generate: {kind, seed, size, density}`: a generated world by reference.
  WorldSpec generated(const YAML::Node& root) const {
    only_keys(root, "a generated world", {"name", "generate"});
    const YAML::Node g = root["generate"];
    only_keys(g, "generate", {"kind", "seed", "size", "density"});
    GeneratorRef ref;
    if (!g["kind"]) fail(g, "generate needs 'kind'");
    ref.kind = text(g["kind"], "generate.kind");
    const double seed = number(g, "seed", "generate", 0.0);
    if (!(seed >= 0 && seed == std::floor(seed) && seed < 9.007e15)) fail(g["seed"], "generate.seed must be a whole number >= 0");
    ref.seed = uint64_t(seed);
    ref.size = vec<3>(g, "size", "generate", ref.size);
    ref.density = number(g, "density", "generate", ref.density);
    WorldSpec w;
    try {
      w = generate_world(ref);
    } catch (const std::invalid_argument& e) {
      fail(g, std::string("generate: ") + e.what());
    }
    if (root["name"]) w.name = text(root["name"], "name");
    w.source = source_;
    return w;
  }

  WorldSpec world(const YAML::Node& root) const {
    if (!root.IsMap()) fail(root, "a world file must be a map");
    if (root["generate"]) return generated(root);
    only_keys(root, "world", {"name", "ground", "bounds", "start", "poses", "objects", "actors"});
    WorldSpec w;
    w.source = source_;
    if (!root["name"]) fail(root, "world needs 'name'");
    w.name = text(root["name"], "name");
    if (const YAML::Node g = root["ground"]) {
      if (g.IsScalar() && g.Scalar() == "none") {
        w.has_ground = false;
      } else {
        only_keys(g, "ground", {"z"});
        w.ground_z = number(g, "z", "ground", 0.0);
      }
    }
    if (const YAML::Node b = root["bounds"]) {
      only_keys(b, "bounds", {"min", "max"});
      w.bounds.min = vec<3>(b, "min", "bounds");
      w.bounds.max = vec<3>(b, "max", "bounds");
      if (!(w.bounds.min.array() < w.bounds.max.array()).all()) fail(b, "bounds.min must be below bounds.max");
    }
    if (const YAML::Node s = root["start"]) w.start = pose(s, "start");
    if (const YAML::Node ps = root["poses"]) {
      if (!ps.IsMap()) fail(ps, "poses must be a map of name: {position, yaw}");
      for (const auto& kv : ps) {
        const std::string name = text(kv.first, "a pose's name");
        w.poses[name] = pose(kv.second, "poses." + name);
      }
    }
    if (const YAML::Node objs = root["objects"]) {
      if (!objs.IsSequence()) fail(objs, "objects must be a list");
      for (const YAML::Node& o : objs) {
        if (!o.IsMap() || o.size() != 1) fail(o, "each object is a map with one key: box, cylinder, wall, mesh, smoke or glass");
        const std::string kind = text(o.begin()->first, "an object's kind");
        const YAML::Node body = o.begin()->second;
        if (kind == "box") w.boxes.push_back(box(body));
        else if (kind == "cylinder") w.cylinders.push_back(cylinder(body));
        else if (kind == "wall") w.walls.push_back(wall(body));
        else if (kind == "mesh") w.meshes.push_back(mesh(body));
        else if (kind == "smoke") w.smoke.push_back(smoke(body));
        else if (kind == "glass") w.glass.push_back(glass(body));
        else fail(o, "unknown object '" + kind + "' (expected box, cylinder, wall, mesh, smoke or glass)");
      }
    }
    if (const YAML::Node acts = root["actors"]) {
      if (!acts.IsSequence()) fail(acts, "actors must be a list");
      for (const YAML::Node& a : acts) w.actors.push_back(actor(a));
    }
    if (!w.bounds.contains(w.start.position)) fail(root["start"] ? root["start"] : root, "start lies outside bounds");
    return w;
  }

 private:
  std::string source_, base_dir_;
};

}  // namespace

WorldSpec parse_world_spec(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw WorldFileError(source_name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  try {
    return Reader(source_name, base_dir).world(root);
  } catch (const YAML::Exception& e) {  // a conversion the reader does not check itself: still this file's error
    throw WorldFileError(source_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

WorldSpec load_world_spec(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldFileError(path + ": cannot open world file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_world_spec(ss.str(), path, dir.empty() ? "." : dir);
}

std::string to_yaml(const WorldSpec& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  if (!s.meshes.empty()) {
    // Thousands of generated triangles are written as the generator's
    // reference; a mesh from a file has no inline form.
    if (!s.generated) throw std::invalid_argument("to_yaml: worlds with meshes cannot be written inline (only generated ones)");
    const GeneratorRef& g = *s.generated;
    e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name << YAML::Key << "generate" << YAML::Value
      << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << g.kind << YAML::Key << "seed"
      << YAML::Value << g.seed << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << g.size.x()
      << g.size.y() << g.size.z() << YAML::EndSeq << YAML::Key << "density" << YAML::Value << g.density
      << YAML::EndMap << YAML::EndMap;
    return std::string(e.c_str()) + "\n";
  }
  auto v3 = [&](const Vec3& v) { e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq; };
  auto yaw_of = [](const Quat& q) {
    const Mat3 R = q.toRotationMatrix();
    return std::atan2(R(1, 0), R(0, 0));
  };
  auto pose = [&](const Pose& p) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
    v3(p.position);
    e << YAML::Key << "yaw" << YAML::Value << yaw_of(p.orientation) << YAML::EndMap;
  };
  e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << s.name;
  e << YAML::Key << "ground" << YAML::Value;
  if (s.has_ground) e << YAML::Flow << YAML::BeginMap << YAML::Key << "z" << YAML::Value << s.ground_z << YAML::EndMap;
  else e << "none";
  e << YAML::Key << "bounds" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value;
  v3(s.bounds.min);
  e << YAML::Key << "max" << YAML::Value;
  v3(s.bounds.max);
  e << YAML::EndMap << YAML::Key << "start" << YAML::Value;
  pose(s.start);
  if (!s.poses.empty()) {
    e << YAML::Key << "poses" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, p] : s.poses) {
      e << YAML::Key << name << YAML::Value;
      pose(p);
    }
    e << YAML::EndMap;
  }
  e << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const BoxSpec& b : s.boxes) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "box" << YAML::Value << YAML::BeginMap << YAML::Key << "center" << YAML::Value;
    v3(b.center);
    e << YAML::Key << "size" << YAML::Value;
    v3(b.size);
    e << YAML::Key << "yaw" << YAML::Value << b.yaw << YAML::EndMap << YAML::EndMap;
  }
  for (const CylinderSpec& c : s.cylinders) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "cylinder" << YAML::Value << YAML::BeginMap << YAML::Key << "base" << YAML::Value;
    v3(c.base);
    e << YAML::Key << "radius" << YAML::Value << c.radius << YAML::Key << "height" << YAML::Value << c.height
      << YAML::EndMap << YAML::EndMap;
  }
  for (const WallSpec& w : s.walls) {
    e << YAML::BeginMap << YAML::Key << "wall" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "from" << YAML::Value << YAML::Flow << YAML::BeginSeq << w.from.x() << w.from.y() << YAML::EndSeq;
    e << YAML::Key << "to" << YAML::Value << YAML::Flow << YAML::BeginSeq << w.to.x() << w.to.y() << YAML::EndSeq;
    e << YAML::Key << "base" << YAML::Value << w.base << YAML::Key << "height" << YAML::Value << w.height
      << YAML::Key << "thickness" << YAML::Value << w.thickness;
    if (!w.openings.empty()) {
      e << YAML::Key << "openings" << YAML::Value << YAML::BeginSeq;
      for (const WallOpening& o : w.openings)
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "offset" << YAML::Value << o.offset << YAML::Key << "width"
          << YAML::Value << o.width << YAML::Key << "bottom" << YAML::Value << o.bottom << YAML::Key << "top"
          << YAML::Value << o.top << YAML::EndMap;
      e << YAML::EndSeq;
    }
    e << YAML::EndMap << YAML::EndMap;
  }
  for (const GlassSpec& g : s.glass) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "glass" << YAML::Value << YAML::BeginMap << YAML::Key << "center"
      << YAML::Value;
    v3(g.pane.center);
    e << YAML::Key << "size" << YAML::Value;
    v3(g.pane.size);
    e << YAML::Key << "yaw" << YAML::Value << g.pane.yaw << YAML::Key << "reflectance" << YAML::Value << g.reflectance
      << YAML::EndMap << YAML::EndMap;
  }
  for (const SmokeSpec& m : s.smoke) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "smoke" << YAML::Value << YAML::BeginMap << YAML::Key << "min"
      << YAML::Value;
    v3(m.region.min);
    e << YAML::Key << "max" << YAML::Value;
    v3(m.region.max);
    e << YAML::Key << "return_rate" << YAML::Value << m.return_rate << YAML::Key << "extinction" << YAML::Value
      << m.extinction << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq;
  if (!s.actors.empty()) {
    e << YAML::Key << "actors" << YAML::Value << YAML::BeginSeq;
    for (const ActorSpec& a : s.actors) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << a.name << YAML::Key << "radius" << YAML::Value
        << a.radius << YAML::Key << "height" << YAML::Value << a.height << YAML::Key << "waypoints" << YAML::Value
        << YAML::BeginSeq;
      for (const ActorWaypoint& w : a.waypoints) {
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << w.t << YAML::Key << "position"
          << YAML::Value;
        v3(w.position);
        e << YAML::EndMap;
      }
      e << YAML::EndSeq << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace kestrel::sim
