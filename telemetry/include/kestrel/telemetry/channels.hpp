#pragma once
// The channels Kestrel publishes, live and in MCAP: topic, schema name and
// JSON schema. Well-known Foxglove schemas where one fits, so that Foxglove
// and Lichtblick draw them without configuration; two small Kestrel schemas
// for what has no well-known one (the estimator's state, the mission status).
#include <string>
#include <vector>

namespace kestrel::telemetry {

struct ChannelSpec {
  std::string topic;
  std::string schema_name;
  std::string schema;  ///< JSON Schema text (schema encoding "jsonschema", message encoding "json")
};

/// Topics, fixed: tests, docs/operator-console.md and the layout name them.
namespace topic {
inline const std::string kScan = "/scan";                  // foxglove.PointCloud, frame lidar
inline const std::string kObstacles = "/map/obstacles";    // foxglove.PointCloud, frame map
inline const std::string kPlannedPath = "/planned_path";   // foxglove.SceneUpdate, line strip in map
inline const std::string kFlownPath = "/flown_path";       // foxglove.PosesInFrame, map
inline const std::string kWaypoint = "/waypoint";          // foxglove.PoseInFrame, map
inline const std::string kPose = "/pose";                  // foxglove.PoseInFrame, base_link in map
inline const std::string kTf = "/tf";                      // foxglove.FrameTransform: map->base_link, base_link->lidar
inline const std::string kEstimator = "/estimator";        // kestrel.EstimatorState
inline const std::string kMission = "/mission";            // kestrel.MissionStatus
inline const std::string kLog = "/log";                    // foxglove.Log: failsafes, faults, operator replies
inline const std::string kGeofence = "/geofence";          // foxglove.SceneUpdate, box edges in map
// Published by the operator (client channels).
inline const std::string kGoal = "/goal";                  // a pose: foxglove.PoseInFrame or geometry_msgs/PoseStamped JSON
inline const std::string kCommand = "/operator_command";   // {"command": "hold" | "land"} (or {"data": ...})
}  // namespace topic

/// Every channel Kestrel publishes, in a fixed order.
const std::vector<ChannelSpec>& kestrel_channels();

}  // namespace kestrel::telemetry
