#pragma once
// What the world generators share (internal to libkestrel_sim): the seeded
// draws, ground poses and horizontal keep-out discs.
#include <cmath>
#include <random>
#include <vector>

#include "kestrel/portable_random.hpp"
#include "kestrel/sim/world_spec.hpp"

namespace kestrel::sim::gen {

using Rng = std::mt19937_64;

// How far under a roof a mission keeps: the vehicle's half height plus the
// planner's clearance, so that a roof first seen on the way up is no surprise.
constexpr double kRoofClearance = 1.0;
// The paper's planner keeps d_min = 1 m from every obstacle (plus a voxel).
constexpr double kPlannerClearance = 1.25;

// Portable (kestrel/portable_random.hpp): a seed is the same world with any
// standard library; with libstdc++ the same as std::uniform_real_distribution.
inline double uni(Rng& rng, double a, double b) { return portable_uniform(rng, a, b); }

inline Pose ground_pose(double x, double y, double z, double yaw) {
  Pose p;
  p.position = Vec3(x, y, z);
  p.orientation = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  return p;
}

/// Horizontal keep-out discs (start, goal, openings).
struct KeepOut {
  std::vector<Eigen::Vector3d> discs;  // x, y, radius
  bool clear(double x, double y, double r) const {
    for (const auto& d : discs)
      if (std::hypot(x - d.x(), y - d.y()) < r + d.z()) return false;
    return true;
  }
  void add(double x, double y, double r) { discs.emplace_back(x, y, r); }
};

}  // namespace kestrel::sim::gen
