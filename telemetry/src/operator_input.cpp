#include "kestrel/telemetry/operator_input.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "kestrel/telemetry/channels.hpp"

namespace kestrel::telemetry {
namespace {
using J = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

OperatorCommand invalid(const std::string& why) {
  OperatorCommand c;
  c.kind = OperatorCommand::Invalid;
  c.problem = why;
  return c;
}
double number(const J& o, const char* k) {
  if (!o.is_object() || !o.contains(k) || !o[k].is_number()) return kNaN;
  return o[k].get<double>();
}
const J* find(const J& j, std::initializer_list<const char*> path) {
  const J* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return nullptr;
    p = &(*p)[k];
  }
  return p;
}
}  // namespace

OperatorCommand parse_goal(const std::string& json) {
  J j;
  try {
    j = J::parse(json);
  } catch (const std::exception& e) {
    return invalid(std::string("goal rejected: not JSON (") + e.what() + ")");
  }
  if (!j.is_object()) return invalid("goal rejected: expected a JSON object (foxglove.PoseInFrame)");
  const J* frame = find(j, {"frame_id"});
  if (!frame) frame = find(j, {"header", "frame_id"});
  if (frame && frame->is_string() && !frame->get<std::string>().empty() && *frame != "map")
    return invalid("goal rejected: frame '" + frame->get<std::string>() + "' is not 'map'");
  const J* pose = find(j, {"pose", "pose"});   // PoseWithCovarianceStamped
  if (!pose || !pose->contains("position")) pose = find(j, {"pose"});  // PoseInFrame, PoseStamped
  const J* position = pose ? find(*pose, {"position"}) : find(j, {"point"});  // PointStamped
  if (!position) return invalid("goal rejected: no pose.position in the message");
  OperatorCommand c;
  c.kind = OperatorCommand::Goal;
  c.position = Vec3(number(*position, "x"), number(*position, "y"), number(*position, "z"));
  c.keep_altitude = c.position.z() == 0.0;
  if (const J* q = pose ? find(*pose, {"orientation"}) : nullptr) {
    const double x = number(*q, "x"), y = number(*q, "y"), z = number(*q, "z"), w = number(*q, "w");
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    if (std::isfinite(n) && n > 1e-6) c.yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    else if (!std::isfinite(n)) c.yaw = std::numeric_limits<double>::infinity();  // present but unreadable: rejected
  }
  return c;
}

OperatorCommand parse_command(const std::string& json) {
  J j;
  try {
    j = J::parse(json);
  } catch (const std::exception& e) {
    return invalid(std::string("command rejected: not JSON (") + e.what() + ")");
  }
  const J* v = find(j, {"command"});
  if (!v) v = find(j, {"data"});
  if (!v || !v->is_string()) return invalid("command rejected: expected {\"command\": \"hold\" | \"land\"}");
  OperatorCommand c;
  if (*v == "hold") c.kind = OperatorCommand::Hold;
  else if (*v == "land") c.kind = OperatorCommand::Land;
  else return invalid("command rejected: unknown command '" + v->get<std::string>() + "' (hold, land)");
  return c;
}

OperatorCommand read_operator_message(const std::string& topic, const std::string& payload) {
  OperatorCommand c = topic == topic::kGoal      ? parse_goal(payload)
                      : topic == topic::kCommand ? parse_command(payload)
                                                 : invalid("operator message on '" + topic + "' ignored: publish goals on " +
                                                           topic::kGoal + ", commands on " + topic::kCommand);
  c.origin = "live console " + topic;
  return c;
}

}  // namespace kestrel::telemetry
