#include "sim_imu_events.hpp"

namespace kestrel::ekf::testing {

TruthState truth_state(const Flight& flight, double t) {
  const Truth tr = flight.at(t);
  TruthState truth;
  truth.t = tr.t;
  truth.pose.position = tr.p;
  truth.pose.orientation = tr.q;
  truth.velocity = tr.v;
  truth.acceleration = tr.a;
  truth.angular_velocity = tr.omega;
  return truth;
}

std::vector<Event> sim_imu_events(const Flight& flight, const sim::ImuConfig& imu_config, SensorConfig s,
                                  uint64_t seed, Vec3* final_accel_bias) {
  s.seed = seed;
  s.imu_rate = imu_config.rate_hz;
  auto events = make_events(flight, s);
  sim::Rng rng(seed);
  sim::ImuModel imu(imu_config, rng);
  for (auto& e : events)
    if (e.is_imu) e.imu = imu.measure(truth_state(flight, e.imu.t), rng);
  if (final_accel_bias != nullptr) *final_accel_bias = imu.accel_bias();
  return events;
}

}  // namespace kestrel::ekf::testing
