#pragma once
// What an operator's client publishes, read into OperatorCommands. Goals are
// accepted in the shapes viewers send: foxglove.PoseInFrame, and the ROS
// geometry_msgs PoseStamped / PoseWithCovarianceStamped / PointStamped JSON
// that Foxglove's and Lichtblick's 3D panel "publish" tool produces. Anything
// unreadable becomes an Invalid command, which the executive answers.
#include <string>

#include "kestrel/flight_observer.hpp"

namespace kestrel::telemetry {

/// A goal pose (JSON). A number that is missing or null (JSON has no NaN) is
/// NaN, which the executive rejects. z exactly 0 (a click on the viewer's
/// ground plane) means: keep the current altitude.
OperatorCommand parse_goal(const std::string& json);
/// {"command": "hold" | "land"} or a std_msgs/String {"data": "hold" | "land"}.
OperatorCommand parse_command(const std::string& json);
/// What a client published on `topic`: a goal on topic::kGoal, a command on
/// topic::kCommand, Invalid (saying where to publish) on any other topic.
/// Its origin names the console and the topic.
OperatorCommand read_operator_message(const std::string& topic, const std::string& payload);

}  // namespace kestrel::telemetry
