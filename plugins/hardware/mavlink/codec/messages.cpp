#include "messages.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace kestrel::mavlink {

size_t type_size(std::string_view t) {
  if (t == "uint8_t" || t == "int8_t" || t == "char" || t == "uint8_t_mavlink_version") return 1;
  if (t == "uint16_t" || t == "int16_t") return 2;
  if (t == "uint32_t" || t == "int32_t" || t == "float") return 4;
  if (t == "uint64_t" || t == "int64_t" || t == "double") return 8;
  throw std::logic_error("mavlink: unknown field type '" + std::string(t) + "'");
}

namespace {


// common.xml, fields in wire order. Extensions are kept so that a peer's
// full payload is read where Kestrel needs a field of it, and written as
// zero (which MAVLink 2's truncation then drops).
const std::map<uint32_t, MessageDef>& definitions() {
  static const std::map<uint32_t, MessageDef> defs = [] {
    std::map<uint32_t, MessageDef> m;
    auto add = [&](MessageDef d) { m.emplace(d.id, std::move(d)); };
    add({0, "HEARTBEAT", {{"uint32_t", "custom_mode"}, {"uint8_t", "type"}, {"uint8_t", "autopilot"},
                          {"uint8_t", "base_mode"}, {"uint8_t", "system_status"},
                          {"uint8_t_mavlink_version", "mavlink_version"}}});
    add({1, "SYS_STATUS", {{"uint32_t", "onboard_control_sensors_present"}, {"uint32_t", "onboard_control_sensors_enabled"},
                           {"uint32_t", "onboard_control_sensors_health"}, {"uint16_t", "load"},
                           {"uint16_t", "voltage_battery"}, {"int16_t", "current_battery"},
                           {"uint16_t", "drop_rate_comm"}, {"uint16_t", "errors_comm"}, {"uint16_t", "errors_count1"},
                           {"uint16_t", "errors_count2"}, {"uint16_t", "errors_count3"}, {"uint16_t", "errors_count4"},
                           {"int8_t", "battery_remaining"},
                           {"uint32_t", "onboard_control_sensors_present_extended", 0, true},
                           {"uint32_t", "onboard_control_sensors_enabled_extended", 0, true},
                           {"uint32_t", "onboard_control_sensors_health_extended", 0, true}}});
    add({26, "SCALED_IMU", {{"uint32_t", "time_boot_ms"}, {"int16_t", "xacc"}, {"int16_t", "yacc"}, {"int16_t", "zacc"},
                            {"int16_t", "xgyro"}, {"int16_t", "ygyro"}, {"int16_t", "zgyro"}, {"int16_t", "xmag"},
                            {"int16_t", "ymag"}, {"int16_t", "zmag"}, {"int16_t", "temperature", 0, true}}});
    add({31, "ATTITUDE_QUATERNION", {{"uint32_t", "time_boot_ms"}, {"float", "q1"}, {"float", "q2"}, {"float", "q3"},
                                     {"float", "q4"}, {"float", "rollspeed"}, {"float", "pitchspeed"},
                                     {"float", "yawspeed"}, {"float", "repr_offset_q", 4, true}}});
    add({32, "LOCAL_POSITION_NED", {{"uint32_t", "time_boot_ms"}, {"float", "x"}, {"float", "y"}, {"float", "z"},
                                    {"float", "vx"}, {"float", "vy"}, {"float", "vz"}}});
    std::vector<FieldDef> rc = {{"uint32_t", "time_boot_ms"}};
    for (const char* c : names::chan) rc.push_back({"uint16_t", c});
    rc.push_back({"uint8_t", "chancount"});
    rc.push_back({"uint8_t", "rssi"});
    add({65, "RC_CHANNELS", rc});
    add({76, "COMMAND_LONG", {{"float", "param1"}, {"float", "param2"}, {"float", "param3"}, {"float", "param4"},
                              {"float", "param5"}, {"float", "param6"}, {"float", "param7"}, {"uint16_t", "command"},
                              {"uint8_t", "target_system"}, {"uint8_t", "target_component"},
                              {"uint8_t", "confirmation"}}});
    add({77, "COMMAND_ACK", {{"uint16_t", "command"}, {"uint8_t", "result"}, {"uint8_t", "progress", 0, true},
                             {"int32_t", "result_param2", 0, true}, {"uint8_t", "target_system", 0, true},
                             {"uint8_t", "target_component", 0, true}}});
    add({82, "SET_ATTITUDE_TARGET", {{"uint32_t", "time_boot_ms"}, {"float", "q", 4}, {"float", "body_roll_rate"},
                                     {"float", "body_pitch_rate"}, {"float", "body_yaw_rate"}, {"float", "thrust"},
                                     {"uint8_t", "target_system"}, {"uint8_t", "target_component"},
                                     {"uint8_t", "type_mask"}, {"float", "thrust_body", 3, true}}});
    add({105, "HIGHRES_IMU", {{"uint64_t", "time_usec"}, {"float", "xacc"}, {"float", "yacc"}, {"float", "zacc"},
                              {"float", "xgyro"}, {"float", "ygyro"}, {"float", "zgyro"}, {"float", "xmag"},
                              {"float", "ymag"}, {"float", "zmag"}, {"float", "abs_pressure"},
                              {"float", "diff_pressure"}, {"float", "pressure_alt"}, {"float", "temperature"},
                              {"uint16_t", "fields_updated"}, {"uint8_t", "id", 0, true}}});
    add({111, "TIMESYNC", {{"int64_t", "tc1"}, {"int64_t", "ts1"}, {"uint8_t", "target_system", 0, true},
                           {"uint8_t", "target_component", 0, true}}});
    add({253, "STATUSTEXT", {{"uint8_t", "severity"}, {"char", "text", 50}, {"uint16_t", "id", 0, true},
                             {"uint8_t", "chunk_seq", 0, true}}});
    return m;
  }();
  return defs;
}

template <class T>
void check_size(const MessageDef& d, std::string_view field, size_t element) {
  if (element != sizeof(T))
    throw std::logic_error("mavlink: " + std::string(d.name) + "." + std::string(field) + " is " +
                           std::to_string(element) + " bytes, written as " + std::to_string(sizeof(T)));
}

}  // namespace

MessageDef::MessageDef(uint32_t id_, const char* name_, std::vector<FieldDef> fields_)
    : id(id_), name(name_), fields(std::move(fields_)) {
  size_t at = 0;
  for (const FieldDef& f : fields) {
    const size_t bytes = type_size(f.type) * std::max<size_t>(1, f.array);
    offsets.push_back(static_cast<uint8_t>(at));
    at += bytes;
    if (!f.extension) base_length = static_cast<uint8_t>(at);
  }
  length = static_cast<uint8_t>(at);
  crc_extra = mavlink::crc_extra(name, fields);
}

std::pair<size_t, size_t> MessageDef::locate(std::string_view field) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (field == fields[i].name) return {offsets[i], type_size(fields[i].type)};
  throw std::logic_error("mavlink: " + std::string(name) + " has no field '" + std::string(field) + "'");
}

const MessageDef* find_message(uint32_t id) {
  const auto& d = definitions();
  auto it = d.find(id);
  return it == d.end() ? nullptr : &it->second;
}

// MAVLink is little-endian on the wire; so is every machine Kestrel builds
// for (x86-64, aarch64), which the static_assert in the test holds.
template <class T>
PayloadWriter& PayloadWriter::put(std::string_view field, T value, size_t index) {
  static_assert(std::is_arithmetic_v<T>);
  const auto [at, size] = def_.locate(field);
  check_size<T>(def_, field, size);
  std::memcpy(bytes_.data() + at + index * size, &value, sizeof(T));
  return *this;
}

PayloadReader::PayloadReader(const MessageDef& def, const std::vector<uint8_t>& payload) : def_(def), bytes_(payload) {
  bytes_.resize(def.length, 0);
}

template <class T>
T PayloadReader::get(std::string_view field, size_t index) const {
  static_assert(std::is_arithmetic_v<T>);
  const auto [at, size] = def_.locate(field);
  check_size<T>(def_, field, size);
  T v;
  std::memcpy(&v, bytes_.data() + at + index * size, sizeof(T));
  return v;
}

// What the typed messages and the tests write and read.
#define KESTREL_MAVLINK_FIELD_TYPE(T)                                                  \
  template PayloadWriter& PayloadWriter::put<T>(std::string_view, T, size_t); \
  template T PayloadReader::get<T>(std::string_view, size_t) const;
KESTREL_MAVLINK_FIELD_TYPE(char)
KESTREL_MAVLINK_FIELD_TYPE(uint8_t)
KESTREL_MAVLINK_FIELD_TYPE(int8_t)
KESTREL_MAVLINK_FIELD_TYPE(uint16_t)
KESTREL_MAVLINK_FIELD_TYPE(int16_t)
KESTREL_MAVLINK_FIELD_TYPE(uint32_t)
KESTREL_MAVLINK_FIELD_TYPE(int32_t)
KESTREL_MAVLINK_FIELD_TYPE(uint64_t)
KESTREL_MAVLINK_FIELD_TYPE(int64_t)
KESTREL_MAVLINK_FIELD_TYPE(float)
#undef KESTREL_MAVLINK_FIELD_TYPE
}  // namespace kestrel::mavlink
