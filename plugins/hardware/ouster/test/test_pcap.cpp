// pcap captures written with libpcap's own writer (fragmented Ethernet/IPv4/
// UDP, lidar and IMU ports, unrelated frames) played through the built
// `ouster` plugin; a truncated capture stops with the file and the record.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "box_scene.hpp"
#include "kestrel/slots/hardware.hpp"
#include "kestrel/testing/load_plugin.hpp"
#include "ouster_source.hpp"
#include "pcap_reader.hpp"
#include "pcap_writer.hpp"
#include "plugin_context.hpp"
#include "synthetic_ouster.hpp"

using namespace kestrel;
using namespace kestrel::ouster;
using namespace kestrel::ouster::testing;
namespace fs = std::filesystem;

namespace {
struct Sink : SensorSink {
  double t_end = 0;
  std::vector<ScanPtr> scans;
  std::vector<ImuSample> imu;
  bool late = false;  ///< something delivered before its time
  void on_scan(ScanPtr s) override {
    late |= s->end_time() > t_end + 1e-9;
    scans.push_back(std::move(s));
  }
  void on_imu(const ImuSample& m) override {
    late |= m.t > t_end + 1e-9;
    imu.push_back(m);
  }
};

std::string test_dir(const std::string& name) {
  const fs::path p = fs::path(KESTREL_BINARY_DIR) / "tests" / "ouster" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

// A stationary sensor in the room, 3 frames and 100 Hz IMU, as a capture.
struct Capture {
  std::string dir, pcap, metadata;
  explicit Capture(const std::string& name, WireProfile profile = WireProfile::Rng19) : dir(test_dir(name)) {
    SyntheticSensor s;
    s.profile = profile;
    const BoxScene room;
    SyntheticOuster syn(s, [room](const Vec3& o, const Vec3& d) { return room.range(o, d); },
                        [](double) { return Iso3(Iso3::Identity()); });
    metadata = s.write_metadata(dir + "/os1.json");
    pcap = dir + "/os1.pcap";
    write_pcap(pcap, syn.capture(3));
  }
};
// Reads a capture to its end; returns the error that stopped it ("" if none).
std::string error_reading(const OusterSourceConfig& c, std::vector<Scan>* scans) {
  std::vector<ImuSample> imu;
  try {
    OusterSource src(c);
    while (src.step(scans, &imu)) {
    }
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

OusterSourceConfig pcap_config(const std::string& pcap, const std::string& metadata) {
  OusterSourceConfig c;
  c.input = OusterSourceConfig::Input::Pcap;
  c.metadata = metadata;
  c.pcap = pcap;
  return c;
}
}  // namespace

TEST(OusterPcap, ThePluginDeliversEverySweepAndImuSampleOnTheFlightClock) {
  for (WireProfile profile : {WireProfile::Legacy, WireProfile::Rng19}) {
    const Capture cap("plugin_" + std::to_string(int(profile)), profile);
    PluginContext ctx;
    auto loaded = kestrel::testing::load_plugin<Hardware>("hardware", "ouster");
    Params p = Params::defaults(*loaded.info.schema);
    p.set("metadata", cap.metadata);
    p.set("source", std::string("pcap"));
    p.set("pcap", cap.pcap);
    p.set("lidar_mount_rpy", std::vector<double>{0, 0, M_PI / 2});
    Hardware& hw = *loaded.instance;
    hw.configure(p, ctx);
    EXPECT_NEAR(hw.lidar_extrinsic().linear()(1, 0), 1.0, 1e-12);
    Sink sink;
    for (int k = 1; k <= 40 && !hw.finished(); ++k) {
      sink.t_end = 0.01 * k;
      hw.advance(sink.t_end, sink);
    }
    EXPECT_TRUE(hw.finished());
    EXPECT_FALSE(sink.late) << "nothing is delivered before its stamp";
    ASSERT_EQ(sink.scans.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(sink.scans[k]->stamp, 0.1 * double(k), 1e-9) << "the first packet is flight time 0";
      EXPECT_EQ(sink.scans[k]->points.size(), size_t(512 * 32));
    }
    ASSERT_EQ(sink.imu.size(), 30u);
    for (const ImuSample& m : sink.imu) {
      EXPECT_NEAR(m.specific_force.z(), 9.80665, 1e-4);
      EXPECT_LT(m.angular_velocity.norm(), 1e-6);
    }
    EXPECT_NEAR(sink.imu[7].t, 0.07, 1e-9);
    const Json r = hw.report();
    EXPECT_EQ(r["sweeps"], 3);
    EXPECT_EQ(r["imu_packets"], 30);
    EXPECT_EQ(r["missing_columns"], 0);
  }
}

TEST(OusterPcap, FragmentedPacketsAreReassembledAndOtherTrafficSkipped) {
  const Capture cap("fragments");
  PcapReader reader(cap.pcap, {7502, 7503});
  Datagram d;
  size_t lidar = 0, imu = 0;
  while (reader.next(&d)) {
    if (d.port == 7502) {
      ++lidar;
      EXPECT_EQ(d.payload.size(), 32u + 16 * (12 + 12 * 32) + 32);
    } else {
      ++imu;
      EXPECT_EQ(d.payload.size(), 48u);
    }
  }
  EXPECT_EQ(lidar, 3u * 32);
  EXPECT_EQ(imu, 30u);
  EXPECT_GT(reader.records(), lidar * 4) << "each lidar packet crossed the MTU in several fragments";
  EXPECT_EQ(reader.abandoned_fragments(), 0u);
}

TEST(OusterPcap, ATruncatedCaptureStopsNamingTheFileAndRecord) {
  const Capture cap("truncated");
  const auto size = fs::file_size(cap.pcap);
  fs::resize_file(cap.pcap, size * 2 / 3);
  std::vector<Scan> scans;
  const std::string m = error_reading(pcap_config(cap.pcap, cap.metadata), &scans);
  EXPECT_NE(m.find("pcap '" + cap.pcap + "', record "), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  EXPECT_GE(scans.size(), 1u) << "what came before the cut was read";
}

TEST(OusterPcap, AFrameCutByTheSnapLengthIsAnErrorNotAShortPacket) {
  const Capture cap("snaplen");
  const std::string cut = cap.dir + "/cut.pcap";
  {
    PcapWriter w(cut, 1500, 256);
    w.udp(7502, std::vector<uint8_t>(6400, 0), 1.7e9);
  }
  std::vector<Scan> scans;
  const std::string m = error_reading(pcap_config(cut, cap.metadata), &scans);
  EXPECT_NE(m.find("pcap '" + cut + "', record 1: the frame was cut to 256 of its 1514 bytes"), std::string::npos) << m;
}

TEST(OusterPcap, CaptureAndMetadataThatDisagreeOrAreMissingAreNamed) {
  const Capture cap("mismatch", WireProfile::Legacy);
  SyntheticSensor other;
  other.profile = WireProfile::Rng19;
  const std::string meta = other.write_metadata(cap.dir + "/rng19.json");
  std::vector<Scan> scans;
  const std::string m = error_reading(pcap_config(cap.pcap, meta), &scans);
  // Records: an ARP frame, the first IMU packet, then the first lidar packet's 5 fragments.
  EXPECT_NE(m.find("pcap '" + cap.pcap + "', record 7:"), std::string::npos) << m;
  EXPECT_NE(m.find("RNG19_RFL8_SIG16_NIR16 profile"), std::string::npos) << m;
  const std::string none = cap.dir + "/none.pcap";
  const std::string n = error_reading(pcap_config(none, cap.metadata), &scans);
  EXPECT_NE(n.find("cannot read pcap '" + none + "'"), std::string::npos) << n;
}

TEST(OusterPcap, KestrelPluginsListsOuster) {
  EXPECT_NO_THROW(kestrel::testing::build_plugins().find("hardware", "ouster"));
}
