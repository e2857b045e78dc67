// The codec's half of the independent check (tests/js/mavlink_codec.test.js,
// node-mavlink the other half):
//   mavlink_probe write FILE   writes one frame of every typed message, fixed values
//   mavlink_probe read FILE    decodes the frames in FILE, one JSON line each
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>

#include "frame.hpp"

using namespace kestrel::mavlink;

namespace {

template <class A>
std::string list(const A& a) {
  std::ostringstream os;
  os.precision(9);
  os << "[";
  for (size_t i = 0; i < a.size(); ++i) os << (i ? "," : "") << +a[i];
  return os.str() + "]";
}

/// The fields the JS side checks, by node-mavlink's names.
std::string fields(const Frame& f) {
  std::ostringstream os;
  os.precision(9);
  if (auto m = decode<Heartbeat>(f))
    os << "\"customMode\":" << m->custom_mode << ",\"type\":" << +m->type << ",\"autopilot\":" << +m->autopilot
       << ",\"baseMode\":" << +m->base_mode << ",\"systemStatus\":" << +m->system_status;
  else if (auto s = decode<SysStatus>(f))
    os << "\"voltageBattery\":" << s->voltage_battery << ",\"currentBattery\":" << s->current_battery
       << ",\"batteryRemaining\":" << +s->battery_remaining;
  else if (auto a = decode<AttitudeQuaternion>(f))
    os << "\"timeBootMs\":" << a->time_boot_ms << ",\"q\":" << list(a->q) << ",\"rates\":" << list(a->rates);
  else if (auto h = decode<HighresImu>(f))
    os << "\"timeUsec\":" << h->time_usec << ",\"acc\":" << list(h->acc) << ",\"gyro\":" << list(h->gyro);
  else if (auto r = decode<RcChannels>(f))
    os << "\"chancount\":" << +r->chancount << ",\"raw\":" << list(r->raw);
  else if (auto t = decode<Timesync>(f))
    os << "\"tc1\":" << t->tc1 << ",\"ts1\":" << t->ts1;
  else if (auto c = decode<CommandAck>(f))
    os << "\"command\":" << c->command << ",\"result\":" << +c->result;
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: mavlink_probe write|read FILE\n";
    return 2;
  }
  const std::string mode = argv[1], path = argv[2];
  if (mode == "write") {
    std::ofstream out(path, std::ios::binary);
    uint8_t seq = 0;
    auto put = [&](const std::vector<uint8_t>& b) { out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size())); };
    put(encode(Heartbeat{0, 2, 8, 0, 4, 3}, 255, 190, seq++));  // a quadrotor, "invalid" autopilot: an onboard computer
    SetAttitudeTarget sat;
    sat.time_boot_ms = 123456;
    sat.target_system = 1;
    sat.target_component = 1;
    sat.type_mask = 0x03;
    sat.q = {0.9961947f, 0.0f, 0.0871557f, 0.0f};  // 10 degrees of pitch
    sat.body_rates = {0, 0, 0.25f};
    sat.thrust = 0.55f;
    put(encode(sat, 255, 190, seq++));
    CommandLong arm{1, 1, 0, 400, {{1.f, 0, 0, 0, 0, 0, 0}}};
    put(encode(arm, 255, 190, seq++));
    put(encode(Timesync{0, 987654321012345ll}, 255, 190, seq++));
    return out ? 0 : 1;
  }
  if (mode == "read") {
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Parser p;
    p.feed(bytes.data(), bytes.size(), [](const Frame& f) {
      std::cout << "{\"msgid\":" << f.msgid << ",\"sysid\":" << +f.sysid << ",\"compid\":" << +f.compid
                << ",\"seq\":" << +f.seq << ",\"v1\":" << (f.v1 ? "true" : "false") << "," << fields(f) << "}\n";
    });
    std::cout << "{\"counts\":{\"frames\":" << p.counts().frames << ",\"bad_checksum\":" << p.counts().bad_checksum
              << ",\"unknown\":" << p.counts().unknown << "}}\n";
    return 0;
  }
  std::cerr << "mavlink_probe: unknown mode '" << mode << "'\n";
  return 2;
}
