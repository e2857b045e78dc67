#pragma once
// Mixed pixels (veiling points) in a sweep (issue 23, item 7).
//
// Where a beam's footprint straddles a depth edge, a real LiDAR returns a
// range between the foreground and the background: points hanging in free
// space behind every edge. Seen from the same hover for seconds they come
// back sweep after sweep, so the map's hit ratio keeps them, and the paper's
// planner found its goal in the outdoor passage "0.54 m from an obstacle"
// that is not there. Such a point lies on a "surface" seen edge-on: the
// segments to both its neighbours along the ring run almost along its beam.
// That is the test (as ROS's laser_filters ScanShadowsFilter does it): a
// point is flagged when, towards both azimuth neighbours (a vertical edge) or
// towards both neighbouring rings in its column (a horizontal edge, a wall's
// top), the angle between its beam and the segment is under `min_angle` (or
// over 180 deg minus it). Real surfaces seen at such a grazing angle go too
// (the ground farther than about 6 times the sensor's height, at 10 deg);
// they come back when the vehicle is nearer.
#include <cstdint>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

/// 1 for each of scan.points that is a mixed pixel, by ring and column
/// (sensor frame, the sensor at the origin). min_angle in rad; <= 0: none.
std::vector<uint8_t> mixed_pixels(const Scan& scan, double min_angle);

}  // namespace kestrel
