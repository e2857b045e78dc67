// JSON Schemas of the published channels. The Foxglove ones describe the
// fields Kestrel fills, with the field names and enum values of Foxglove's
// well-known schemas (docs.foxglove.dev, "Schemas"); viewers pick the
// renderer by schema name.
#include "kestrel/telemetry/channels.hpp"

#include <nlohmann/json.hpp>

namespace kestrel::telemetry {
namespace {
using J = nlohmann::json;

J obj(const std::string& title, J props) {
  J o = {{"type", "object"}, {"properties", std::move(props)}};
  if (!title.empty()) o["title"] = title;
  return o;
}
J num() { return {{"type", "number"}}; }
J integer() { return {{"type", "integer"}, {"minimum", 0}}; }
J str() { return {{"type", "string"}}; }
J boolean() { return {{"type", "boolean"}}; }
J arr(J items) { return {{"type", "array"}, {"items", std::move(items)}}; }
J time() { return obj("time", {{"sec", integer()}, {"nsec", integer()}}); }
J vec3(const std::string& t = "foxglove.Vector3") { return obj(t, {{"x", num()}, {"y", num()}, {"z", num()}}); }
J quat() { return obj("foxglove.Quaternion", {{"x", num()}, {"y", num()}, {"z", num()}, {"w", num()}}); }
J pose() { return obj("foxglove.Pose", {{"position", vec3()}, {"orientation", quat()}}); }
J color() { return obj("foxglove.Color", {{"r", num()}, {"g", num()}, {"b", num()}, {"a", num()}}); }
J enum_of(std::initializer_list<std::pair<const char*, int>> values) {
  J one = J::array();
  for (const auto& [name, v] : values) one.push_back({{"title", name}, {"const", v}});
  return {{"type", "integer"}, {"oneOf", one}};
}
std::string schema(J s) {
  s["$comment"] = "Kestrel operator console (subset of the fields of the well-known schema)";
  return s.dump();
}

std::string point_cloud() {
  J field = obj("foxglove.PackedElementField",
                {{"name", str()},
                 {"offset", integer()},
                 {"type", enum_of({{"UNKNOWN", 0}, {"UINT8", 1}, {"INT8", 2}, {"UINT16", 3}, {"INT16", 4},
                                   {"UINT32", 5}, {"INT32", 6}, {"FLOAT32", 7}, {"FLOAT64", 8}})}});
  return schema(obj("foxglove.PointCloud", {{"timestamp", time()},
                                            {"frame_id", str()},
                                            {"pose", pose()},
                                            {"point_stride", integer()},
                                            {"fields", arr(field)},
                                            {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}}));
}

std::string scene_update() {
  J cube = obj("foxglove.CubePrimitive", {{"pose", pose()}, {"size", vec3()}, {"color", color()}});
  J line = obj("foxglove.LinePrimitive",
               {{"type", enum_of({{"LINE_STRIP", 0}, {"LINE_LOOP", 1}, {"LINE_LIST", 2}})},
                {"pose", pose()},
                {"thickness", num()},
                {"scale_invariant", boolean()},
                {"points", arr(vec3("foxglove.Point3"))},
                {"color", color()},
                {"colors", arr(color())},
                {"indices", arr(integer())}});
  J kv = obj("foxglove.KeyValuePair", {{"key", str()}, {"value", str()}});
  J entity = obj("foxglove.SceneEntity", {{"timestamp", time()},
                                          {"frame_id", str()},
                                          {"id", str()},
                                          {"lifetime", obj("duration", {{"sec", integer()}, {"nsec", integer()}})},
                                          {"frame_locked", boolean()},
                                          {"metadata", arr(kv)},
                                          {"arrows", arr(J::object())},
                                          {"cubes", arr(cube)},
                                          {"spheres", arr(J::object())},
                                          {"cylinders", arr(J::object())},
                                          {"lines", arr(line)},
                                          {"triangles", arr(J::object())},
                                          {"texts", arr(J::object())},
                                          {"models", arr(J::object())}});
  J deletion = obj("foxglove.SceneEntityDeletion",
                   {{"timestamp", time()}, {"type", enum_of({{"MATCHING_ID", 0}, {"ALL", 1}})}, {"id", str()}});
  return schema(obj("foxglove.SceneUpdate", {{"deletions", arr(deletion)}, {"entities", arr(entity)}}));
}

std::string pose_in_frame() {
  return schema(obj("foxglove.PoseInFrame", {{"timestamp", time()}, {"frame_id", str()}, {"pose", pose()}}));
}
std::string poses_in_frame() {
  return schema(obj("foxglove.PosesInFrame", {{"timestamp", time()}, {"frame_id", str()}, {"poses", arr(pose())}}));
}
std::string frame_transform() {
  return schema(obj("foxglove.FrameTransform", {{"timestamp", time()},
                                                {"parent_frame_id", str()},
                                                {"child_frame_id", str()},
                                                {"translation", vec3()},
                                                {"rotation", quat()}}));
}
std::string log() {
  return schema(obj("foxglove.Log",
                    {{"timestamp", time()},
                     {"level", enum_of({{"UNKNOWN", 0}, {"DEBUG", 1}, {"INFO", 2}, {"WARNING", 3}, {"ERROR", 4}, {"FATAL", 5}})},
                     {"message", str()},
                     {"name", str()},
                     {"file", str()},
                     {"line", integer()}}));
}
std::string estimator_state() {
  return obj("kestrel.EstimatorState", {{"timestamp", time()},
                                        {"position", vec3()},
                                        {"velocity", vec3()},
                                        {"acceleration", vec3()},
                                        {"yaw", num()},
                                        {"speed", num()}})
      .dump();
}
std::string mission_status() {
  return obj("kestrel.MissionStatus", {{"timestamp", time()},
                                       {"mission", str()},
                                       {"phase", str()},
                                       {"mode", str()},
                                       {"waypoint", vec3()},
                                       {"waypoint_yaw", num()}})
      .dump();
}

}  // namespace

const std::vector<ChannelSpec>& kestrel_channels() {
  static const std::vector<ChannelSpec> c = {
      {topic::kScan, "foxglove.PointCloud", point_cloud()},
      {topic::kObstacles, "foxglove.PointCloud", point_cloud()},
      {topic::kPlannedPath, "foxglove.SceneUpdate", scene_update()},
      {topic::kFlownPath, "foxglove.PosesInFrame", poses_in_frame()},
      {topic::kWaypoint, "foxglove.PoseInFrame", pose_in_frame()},
      {topic::kPose, "foxglove.PoseInFrame", pose_in_frame()},
      {topic::kTf, "foxglove.FrameTransform", frame_transform()},
      {topic::kEstimator, "kestrel.EstimatorState", estimator_state()},
      {topic::kMission, "kestrel.MissionStatus", mission_status()},
      {topic::kLog, "foxglove.Log", log()},
      {topic::kGeofence, "foxglove.SceneUpdate", scene_update()},
  };
  return c;
}

}  // namespace kestrel::telemetry
