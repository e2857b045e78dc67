#pragma once
// A vehicle's hardware in two halves (the pipeline's `lidar:` section): the
// autopilot's plugin flies the vehicle and gives the IMU, the attitude and
// the flight controller's status; the LiDAR's plugin gives the scans and
// says where the LiDAR sits. The executive sees one Hardware, as it sees
// the simulator. A LiDAR's own IMU (an Ouster's) is not used: the
// autopilot's is the one its attitude is fused from.
#include <memory>

#include "kestrel/slots/hardware.hpp"

namespace kestrel {

class LidarComposite final : public Hardware {
 public:
  LidarComposite(std::shared_ptr<Hardware> vehicle, std::shared_ptr<Hardware> lidar)
      : vehicle_(std::move(vehicle)), lidar_(std::move(lidar)) {}

  void configure(const Params&, Context&) override {}  // each half is configured on its own
  void activate() override {
    vehicle_->activate();
    lidar_->activate();
  }
  void deactivate() override {
    lidar_->deactivate();
    vehicle_->deactivate();
  }
  void advance(double t_end, SensorSink& sink) override {
    vehicle_->advance(t_end, sink);
    ScansOnly scans(sink);
    lidar_->advance(t_end, scans);
  }
  void command(const AttitudeCommand& cmd) override { vehicle_->command(cmd); }
  Iso3 lidar_extrinsic() const override { return lidar_->lidar_extrinsic(); }
  const GroundTruthSource* ground_truth() const override { return vehicle_->ground_truth(); }
  Pose initial_pose() const override { return vehicle_->initial_pose(); }
  bool finished() const override { return vehicle_->finished() || lidar_->finished(); }
  bool failsafe(const std::string& why) override { return vehicle_->failsafe(why); }
  FlightControllerStatus flight_controller() const override { return vehicle_->flight_controller(); }
  Json report() const override { return {{"vehicle", vehicle_->report()}, {"lidar", lidar_->report()}}; }

 private:
  class ScansOnly final : public SensorSink {
   public:
    explicit ScansOnly(SensorSink& to) : to_(to) {}
    void on_scan(ScanPtr scan) override { to_.on_scan(std::move(scan)); }
    void on_imu(const ImuSample&) override {}
    void on_scan_progress(const ScanProgress& p) override { to_.on_scan_progress(p); }

   private:
    SensorSink& to_;
  };
  std::shared_ptr<Hardware> vehicle_, lidar_;
};

}  // namespace kestrel
