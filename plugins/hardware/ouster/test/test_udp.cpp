// The live input: the plugin binds the lidar and IMU ports and drains them
// in advance(); packets sent to it over loopback become sweeps on the
// flight clock of the advance() that received the first one.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>

#include "box_scene.hpp"
#include "kestrel/slots/hardware.hpp"
#include "kestrel/testing/load_plugin.hpp"
#include "plugin_context.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster::testing;
namespace fs = std::filesystem;

namespace {
struct Collect : SensorSink {
  std::vector<ScanPtr> scans;
  std::vector<ImuSample> imu;
  void on_scan(ScanPtr s) override { scans.push_back(std::move(s)); }
  void on_imu(const ImuSample& m) override { imu.push_back(m); }
};

// A port nobody listens on now (the kernel's choice for port 0).
uint16_t free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

void send_to(int fd, uint16_t port, const std::vector<uint8_t>& payload) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::sendto(fd, payload.data(), payload.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a),
            ssize_t(payload.size()));
}
}  // namespace

TEST(OusterUdp, ThePluginTurnsLivePacketsIntoSweepsOnTheFlightClock) {
  const fs::path dir = fs::path(KESTREL_BINARY_DIR) / "tests" / "ouster" / "udp";
  fs::create_directories(dir);
  SyntheticSensor s;
  s.lidar_port = free_port();
  s.imu_port = free_port();
  if (s.imu_port == s.lidar_port) s.imu_port = uint16_t(s.lidar_port + 1);
  const BoxScene room;
  const SyntheticOuster syn(s, [&](const Vec3& o, const Vec3& d) { return room.range(o, d); },
                            [](double) { return Iso3(Iso3::Identity()); });
  const std::string metadata = s.write_metadata((dir / "os1.json").string());

  auto loaded = kestrel::testing::load_plugin<Hardware>("hardware", "ouster");
  Params p = Params::defaults(*loaded.info.schema);
  p.set("metadata", metadata);
  p.set("bind_address", std::string("127.0.0.1"));
  PluginContext ctx;
  Hardware& hw = *loaded.instance;
  hw.configure(p, ctx);  // source udp, the metadata's ports

  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  Collect sink;
  const double t_first = 5.0;  // the flight clock when the first packet is drained
  // Three frames and the first packet of a fourth (which closes the third),
  // drained as they are sent so that no socket buffer overflows.
  std::vector<TimedPacket> packets = syn.capture(3);
  packets.push_back(syn.lidar_packets(4)[size_t(3 * s.columns / 16)]);
  for (const TimedPacket& tp : packets) {
    send_to(tx, tp.port, tp.payload);
    hw.advance(t_first, sink);
  }
  ::close(tx);
  // Loopback delivers at once; a few more rounds in case the kernel is slow to queue.
  for (int k = 0; k < 1000 && sink.scans.size() < 3; ++k) {
    hw.advance(t_first + 1.0, sink);
    if (sink.scans.size() < 3) ::usleep(1000);
  }
  ASSERT_EQ(sink.scans.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(sink.scans[k]->stamp, t_first + 0.1 * double(k), 1e-9);
    EXPECT_EQ(sink.scans[k]->points.size(), size_t(512 * 32));
  }
  EXPECT_EQ(sink.imu.size(), 30u);
  EXPECT_FALSE(hw.finished()) << "a live sensor never ends";
}
