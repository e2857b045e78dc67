#pragma once
// The channels the control loop records, laid out once (record.hpp): the
// loop queues numbers and texts, the recorder's thread makes the JSON. The
// fields are those of docs/flight-recording.md.
#include <string_view>

#include "kestrel/recorder.hpp"

namespace kestrel {

inline const RecordLayout kImuRecord{"imu", {{"f", 3}, {"w", 3}, {"q", 4}}};
inline const RecordLayout kStateRecord{"state", {{"p", 3}, {"v", 3}, {"a", 3}, {"yaw", 1}, {"valid", 1, RecordField::Bool}}};
inline const RecordLayout kCommandRecord{"command", {{"roll", 1}, {"pitch", 1}, {"climb_rate", 1}, {"yaw_rate", 1},
                                                     {"armed", 1, RecordField::Bool}}};
inline const RecordLayout kTruthRecord{"truth", {{"p", 3}, {"v", 3}, {"yaw", 1}, {"q", 4}, {"a", 3}, {"clearance", 1},
                                                 {"collisions", 1, RecordField::Integer}, {"tracking_error", 1}}};
inline const RecordLayout kOdometryRecord{"odometry", {{"p", 3}, {"q", 4}, {"degenerate", 1, RecordField::Bool}, {"delivered", 1}}};
inline const RecordLayout kWaypointRecord{"waypoint", {{"p", 3}, {"yaw", 1}, {"status", 1, RecordField::Text},
                                                       {"phase", 1, RecordField::Text}}};
inline const RecordLayout kLogRecord{"log", {{"level", 1, RecordField::Text}, {"source", 1, RecordField::Text},
                                             {"msg", 1, RecordField::Text}}};
inline const RecordLayout kModeRecord{"mode", {{"from", 1, RecordField::Text}, {"event", 1, RecordField::Text},
                                               {"to", 1, RecordField::Text}, {"cause", 1, RecordField::Text}}};
inline const RecordLayout kFailsafeRecord{"failsafe", {{"from", 1, RecordField::Text}, {"to", 1, RecordField::Text},
                                                       {"cause", 1, RecordField::Text}}};
inline const RecordLayout kFlightControllerRecord{
    "flight_controller",
    {{"phase", 1, RecordField::Text}, {"mode", 1, RecordField::Text}, {"armed", 1, RecordField::Bool},
     {"in_control", 1, RecordField::Bool}, {"link_ok", 1, RecordField::Bool}, {"battery_voltage", 1},
     {"battery_remaining", 1}, {"clock_offset_s", 1}, {"reason", 1, RecordField::Text}}};
inline const RecordLayout kPlanTimingRecord{"plan", {{"plan_time_s", 1}}, /*timing=*/true};

/// One line of the "log" channel.
inline void record_log(Recorder* rec, double t, std::string_view level, std::string_view source, std::string_view msg) {
  if (rec) rec->write_record(kLogRecord, t, {}, {level, source, msg});
}

}  // namespace kestrel
