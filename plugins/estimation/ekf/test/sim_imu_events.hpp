#pragma once
// The synthetic flight's odometry events with every IMU sample replaced by
// the simulator's flight-controller model (kestrel::sim::ImuModel: white
// noise, bias random walks, a correlated attitude error that it reports as
// its accuracy, yaw drift). Shared by the estimators' tests.
#include <cstdint>
#include <vector>

#include "kestrel/sim/imu.hpp"
#include "synthetic_flight.hpp"

namespace kestrel::ekf::testing {

/// `final_accel_bias`, if given, receives the model's accelerometer bias at the last sample.
std::vector<Event> sim_imu_events(const Flight& flight, const sim::ImuConfig& imu_config, SensorConfig s,
                                  uint64_t seed, Vec3* final_accel_bias = nullptr);

/// The simulator's truth type for a synthetic flight's state at t.
TruthState truth_state(const Flight& flight, double t);

}  // namespace kestrel::ekf::testing
