#pragma once
// The LiDAR tests' world and sensor: a closed room in which every beam
// returns, and the OS0 geometry without noise, dropout or the body mask.
#include <memory>

#include "kestrel/sim/lidar.hpp"

namespace kestrel::sim::testing {

/// A closed room 20 m x 20 m x 10 m around the origin (floor 2 m below):
/// every beam returns. `with_pillar`: a 0.6 m pillar 3 m ahead along +x, 7 m
/// in front of the wall (depth edges).
inline WorldPtr closed_room(bool with_pillar = false) {
  WorldSpec s;
  s.name = "room";
  s.ground_z = -2.0;
  s.boxes.push_back({Vec3(10.5, 0, 3), Vec3(1, 22, 12), 0.0});
  s.boxes.push_back({Vec3(-10.5, 0, 3), Vec3(1, 22, 12), 0.0});
  s.boxes.push_back({Vec3(0, 10.5, 3), Vec3(22, 1, 12), 0.0});
  s.boxes.push_back({Vec3(0, -10.5, 3), Vec3(22, 1, 12), 0.0});
  s.boxes.push_back({Vec3(0, 0, 8.5), Vec3(22, 22, 1), 0.0});
  if (with_pillar) s.boxes.push_back({Vec3(3, 0, 3), Vec3(0.6, 0.6, 12), 0.0});
  return std::make_shared<World>(s);
}

/// The OS0 geometry, exact: no range noise, dropout, grazing loss or body mask.
inline LidarConfig ideal() {
  LidarConfig c;
  c.range_noise = 0.0;
  c.dropout = 0.0;
  c.grazing_cos = 0.0;
  c.mask_body = false;
  return c;
}

}  // namespace kestrel::sim::testing
