#pragma once
// The MAVLink common messages Kestrel speaks with an autopilot (issue 25),
// each defined once as common.xml defines it (fields in wire order: the
// base fields sorted by type size, largest first, then the extensions), and
// a typed struct per message that writes and reads its payload through that
// definition. The wire layout and CRC_EXTRA are derived from the definition,
// never written down twice; the tests hold CRC_EXTRA against the published
// values and node-mavlink decodes what this writes.
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "crc.hpp"

namespace kestrel::mavlink {

struct MessageDef {
  /// Derives the lengths, offsets and CRC_EXTRA from the fields.
  MessageDef(uint32_t id, const char* name, std::vector<FieldDef> fields);
  uint32_t id;
  const char* name;
  std::vector<FieldDef> fields;  ///< wire order
  // Derived from the fields:
  uint8_t crc_extra = 0;
  uint8_t base_length = 0;  ///< bytes of the base fields (a MAVLink 1 payload)
  uint8_t length = 0;       ///< with the extensions
  std::vector<uint8_t> offsets;
  /// Byte offset and element size of a field; throws std::logic_error for a name it lacks.
  std::pair<size_t, size_t> locate(std::string_view field) const;
};

/// The definition of a message id Kestrel knows, or nullptr.
const MessageDef* find_message(uint32_t id);
/// Bytes of a scalar of a common.xml type ("float": 4, "uint8_t_mavlink_version": 1).
size_t type_size(std::string_view type);

/// A payload being written: every field starts at zero.
class PayloadWriter {
 public:
  explicit PayloadWriter(const MessageDef& def) : def_(def), bytes_(def.length, 0) {}
  template <class T>
  PayloadWriter& put(std::string_view field, T value, size_t index = 0);
  /// The messages' field lists (fields() below) write through this.
  template <class T>
  void operator()(std::string_view field, const T& value, size_t index = 0) { put(field, value, index); }
  template <class T, size_t N>
  void operator()(std::string_view field, const std::array<T, N>& values) {
    for (size_t i = 0; i < N; ++i) put(field, values[i], i);
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  const MessageDef& def_;
  std::vector<uint8_t> bytes_;
};

/// A received payload, zero-padded to the definition's length (MAVLink 2
/// drops trailing zero bytes; an older peer sends no extensions).
class PayloadReader {
 public:
  PayloadReader(const MessageDef& def, const std::vector<uint8_t>& payload);
  template <class T>
  T get(std::string_view field, size_t index = 0) const;
  /// The messages' field lists read through this.
  template <class T>
  void operator()(std::string_view field, T& value, size_t index = 0) const { value = get<T>(field, index); }
  template <class T, size_t N>
  void operator()(std::string_view field, std::array<T, N>& values) const {
    for (size_t i = 0; i < N; ++i) values[i] = get<T>(field, i);
  }

 private:
  const MessageDef& def_;
  std::vector<uint8_t> bytes_;
};

// ---- The messages (ids and units as common.xml gives them) ----
// Each lists its fields once, in fields(message, io): io is a PayloadWriter
// (message const) or a PayloadReader, so writing and reading cannot disagree.

namespace names {
inline constexpr const char* acc[3] = {"xacc", "yacc", "zacc"};
inline constexpr const char* gyro[3] = {"xgyro", "ygyro", "zgyro"};
inline constexpr const char* q[4] = {"q1", "q2", "q3", "q4"};
inline constexpr const char* speed[3] = {"rollspeed", "pitchspeed", "yawspeed"};
inline constexpr const char* body_rate[3] = {"body_roll_rate", "body_pitch_rate", "body_yaw_rate"};
inline constexpr const char* param[7] = {"param1", "param2", "param3", "param4", "param5", "param6", "param7"};
inline constexpr const char* chan[18] = {"chan1_raw",  "chan2_raw",  "chan3_raw",  "chan4_raw",  "chan5_raw",
                                         "chan6_raw",  "chan7_raw",  "chan8_raw",  "chan9_raw",  "chan10_raw",
                                         "chan11_raw", "chan12_raw", "chan13_raw", "chan14_raw", "chan15_raw",
                                         "chan16_raw", "chan17_raw", "chan18_raw"};
}  // namespace names

/// Each element of a[] under its own field name (xacc, yacc, zacc).
template <class IO, class A, size_t N>
void each(IO& io, const char* const (&field)[N], A& a) {
  for (size_t i = 0; i < N; ++i) io(field[i], a[i]);
}

struct Heartbeat {
  static constexpr uint32_t kId = 0;
  uint32_t custom_mode = 0;
  uint8_t type = 0, autopilot = 0, base_mode = 0, system_status = 0, mavlink_version = 3;
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("custom_mode", m.custom_mode), io("type", m.type), io("autopilot", m.autopilot), io("base_mode", m.base_mode);
    io("system_status", m.system_status), io("mavlink_version", m.mavlink_version);
  }
};

struct SysStatus {
  static constexpr uint32_t kId = 1;
  uint32_t sensors_present = 0, sensors_enabled = 0, sensors_health = 0;
  uint16_t load = 0;             ///< d%
  uint16_t voltage_battery = 0;  ///< mV, UINT16_MAX unknown
  int16_t current_battery = -1;  ///< cA, -1 unknown
  int8_t battery_remaining = -1; ///< %, -1 unknown
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("onboard_control_sensors_present", m.sensors_present), io("onboard_control_sensors_enabled", m.sensors_enabled);
    io("onboard_control_sensors_health", m.sensors_health), io("load", m.load);
    io("voltage_battery", m.voltage_battery), io("current_battery", m.current_battery);
    io("battery_remaining", m.battery_remaining);
  }
};

struct ScaledImu {
  static constexpr uint32_t kId = 26;
  uint32_t time_boot_ms = 0;
  std::array<int16_t, 3> acc{};   ///< mG
  std::array<int16_t, 3> gyro{};  ///< mrad/s
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_boot_ms", m.time_boot_ms), each(io, names::acc, m.acc), each(io, names::gyro, m.gyro);
  }
};

struct AttitudeQuaternion {
  static constexpr uint32_t kId = 31;
  uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w, x, y, z: body (FRD) to local NED
  std::array<float, 3> rates{};        ///< rad/s, roll, pitch, yaw
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_boot_ms", m.time_boot_ms), each(io, names::q, m.q), each(io, names::speed, m.rates);
  }
};

struct LocalPositionNed {
  static constexpr uint32_t kId = 32;
  uint32_t time_boot_ms = 0;
  std::array<float, 3> p{};  ///< m, north east down from the autopilot's origin
  std::array<float, 3> v{};  ///< m/s
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_boot_ms", m.time_boot_ms), io("x", m.p[0]), io("y", m.p[1]), io("z", m.p[2]);
    io("vx", m.v[0]), io("vy", m.v[1]), io("vz", m.v[2]);
  }
};

struct RcChannels {
  static constexpr uint32_t kId = 65;
  uint32_t time_boot_ms = 0;
  std::array<uint16_t, 18> raw{};  ///< us, UINT16_MAX unused
  uint8_t chancount = 0, rssi = 255;
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_boot_ms", m.time_boot_ms), each(io, names::chan, m.raw), io("chancount", m.chancount), io("rssi", m.rssi);
  }
};

struct CommandLong {
  static constexpr uint32_t kId = 76;
  uint8_t target_system = 0, target_component = 0, confirmation = 0;
  uint16_t command = 0;
  std::array<float, 7> param{};
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("target_system", m.target_system), io("target_component", m.target_component);
    io("confirmation", m.confirmation), io("command", m.command), each(io, names::param, m.param);
  }
};

struct CommandAck {
  static constexpr uint32_t kId = 77;
  uint16_t command = 0;
  uint8_t result = 0;  ///< MAV_RESULT
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("command", m.command), io("result", m.result);
  }
};

struct SetAttitudeTarget {
  static constexpr uint32_t kId = 82;
  uint32_t time_boot_ms = 0;
  uint8_t target_system = 0, target_component = 0, type_mask = 0;
  std::array<float, 4> q{1, 0, 0, 0};  ///< w, x, y, z: body (FRD) to local NED
  std::array<float, 3> body_rates{};   ///< rad/s
  float thrust = 0;                    ///< 0..1
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_boot_ms", m.time_boot_ms), io("target_system", m.target_system);
    io("target_component", m.target_component), io("type_mask", m.type_mask), io("q", m.q);
    each(io, names::body_rate, m.body_rates), io("thrust", m.thrust);
  }
};

struct HighresImu {
  static constexpr uint32_t kId = 105;
  uint64_t time_usec = 0;
  std::array<float, 3> acc{};   ///< m/s^2
  std::array<float, 3> gyro{};  ///< rad/s
  uint16_t fields_updated = 0;
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("time_usec", m.time_usec), each(io, names::acc, m.acc), each(io, names::gyro, m.gyro);
    io("fields_updated", m.fields_updated);
  }
};

struct Timesync {
  static constexpr uint32_t kId = 111;
  int64_t tc1 = 0, ts1 = 0;  ///< ns
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("tc1", m.tc1), io("ts1", m.ts1);
  }
};

/// The autopilot's own words: why it refused a mode or an arming.
struct StatusText {
  static constexpr uint32_t kId = 253;
  uint8_t severity = 6;  ///< MAV_SEVERITY: 0 emergency .. 7 debug
  std::array<char, 50> text{};  ///< not NUL-terminated when all 50 are used
  template <class M, class IO>
  static void fields(M& m, IO& io) {
    io("severity", m.severity), io("text", m.text);
  }
  std::string str() const { return std::string(text.data(), strnlen(text.data(), text.size())); }
};

/// A typed message's payload.
template <class M>
std::vector<uint8_t> payload_of(const M& m) {
  PayloadWriter w(*find_message(M::kId));
  M::fields(m, w);
  return w.bytes();
}
/// A typed message read from a payload of its id.
template <class M>
M message_from(const PayloadReader& r) {
  M m;
  M::fields(m, r);
  return m;
}

}  // namespace kestrel::mavlink
