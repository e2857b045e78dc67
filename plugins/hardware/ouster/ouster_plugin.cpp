// Hardware `ouster`: an Ouster OS-series LiDAR (and its IMU) as the
// vehicle's sensors, live over UDP or replayed from a pcap capture. It is
// the LiDAR half of a vehicle: commands go nowhere (an autopilot plugin
// flies the vehicle and can own an OusterSource of its own for the LiDAR).
#include <cmath>

#include "kestrel/slots/hardware.hpp"
#include "ouster_source.hpp"

namespace kestrel::ouster {
namespace {

Iso3 mount(const Params& p) {
  const std::vector<double>& xyz = p.get_vector("lidar_mount_xyz");
  const std::vector<double>& rpy = p.get_vector("lidar_mount_rpy");
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(xyz[0], xyz[1], xyz[2]);
  T.linear() = (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
                   .toRotationMatrix();
  return T;
}

class OusterHardware final : public Hardware {
 public:
  void configure(const Params& p, Context& ctx) override {
    OusterSourceConfig c;
    c.metadata = ctx.resolve_path(p.get_string("metadata"));
    const std::string pcap = p.get_string("pcap");
    c.input = p.get_string("source") == "pcap" ? OusterSourceConfig::Input::Pcap : OusterSourceConfig::Input::Udp;
    if (c.input == OusterSourceConfig::Input::Pcap) {
      if (pcap.empty()) throw std::invalid_argument("ouster: source 'pcap' needs the parameter 'pcap' (the capture)");
      c.pcap = ctx.resolve_path(pcap);
    } else if (!pcap.empty()) {
      ctx.log(LogLevel::Warn, "ouster: 'pcap' is ignored with source 'udp' (the live sensor)");
    }
    c.lidar_port = int(p.get_int("lidar_port"));
    c.imu_port = int(p.get_int("imu_port"));
    c.bind_address = p.get_string("bind_address");
    c.imu = p.get_bool("imu");
    c.max_time_jump = p.get_double("max_time_jump");
    c.lidar_extrinsic = mount(p);
    extrinsic_ = c.lidar_extrinsic;
    source_ = std::make_unique<OusterSource>(c);
    const SensorInfo& s = source_->sensor();
    ctx.log(LogLevel::Info, "ouster: " + (s.prod_line.empty() ? std::string("sensor") : s.prod_line) + " " +
                                std::to_string(s.columns_per_frame) + "x" + std::to_string(s.rate_hz) + ", " +
                                std::to_string(s.pixels_per_column) + " beams, " + to_string(s.profile) + ", " +
                                (c.input == OusterSourceConfig::Input::Pcap ? "pcap " + c.pcap
                                                                            : "UDP port " +
                                                                                  std::to_string(lidar_port_of(c, s))));
  }
  void advance(double t_end, SensorSink& sink) override { source_->advance(t_end, sink); }
  void command(const AttitudeCommand&) override {}
  Iso3 lidar_extrinsic() const override { return extrinsic_; }
  bool finished() const override { return source_->finished(); }
  Json report() const override { return source_->report(); }

 private:
  std::unique_ptr<OusterSource> source_;
  Iso3 extrinsic_ = Iso3::Identity();
};

ParamSchema schema() {
  return ParamSchema()
      .add_string("metadata", "", "the sensor's metadata JSON (GET /api/v1/sensor/metadata, or the file next to a pcap)")
      .required()
      .add_enum("source", "udp", {"udp", "pcap"}, "udp: the live sensor; pcap: a capture")
      .add_string("pcap", "", "the capture to replay (source pcap), relative to the config")
      .add_int("lidar_port", 0, "", 0, 65535, "UDP port of the lidar packets; 0: the metadata's udp_port_lidar, else 7502")
      .add_int("imu_port", 0, "", 0, 65535, "UDP port of the IMU packets; 0: the metadata's udp_port_imu, else 7503")
      .add_string("bind_address", "", "live: the local IPv4 address to listen on; empty: every interface")
      .add_bool("imu", true, "deliver the sensor's IMU (accelerometer and gyro, rotated into base_link)")
      .add_double("max_time_jump", 1.0, "s", 0, 3600,
                  "largest step between consecutive stamps of the lidar or IMU stream; a larger one, or any step "
                  "back, stops the input with an error (0: no limit on steps forward)")
      .add_vector("lidar_mount_xyz", {0, 0, 0}, "m", 3, -5, 5, "the Ouster sensor frame's origin in base_link")
      .add_vector("lidar_mount_rpy", {0, 0, 0}, "rad", 3, -M_PI, M_PI,
                  "the Ouster sensor frame's roll, pitch, yaw in base_link");
}

}  // namespace
}  // namespace kestrel::ouster

KESTREL_PLUGIN(hardware, ouster, "1.0.0", "An Ouster LiDAR and its IMU, live over UDP or from a pcap capture",
               kestrel::ouster::OusterHardware, kestrel::ouster::schema)
