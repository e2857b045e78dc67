#pragma once
// Point times for a cloud whose driver wrote none: a spinning LiDAR fires
// its columns at a steady rate, so a point's time is its azimuth's angle
// from the first point's, swept in the head's sense of rotation, over the
// sweep period.
//
// The sense is not assumed from the sensor's make: it is read from the
// cloud's point order, which every driver keeps as the firing order
// (Velodyne's in firing sequence; Ouster's row-major, each row a beam's
// columns in firing order). The median step of azimuth between neighbouring
// points gives it. Velodyne's heads spin clockwise seen from above (VLP-16
// manual, "Sensor Origin and Frame of Reference"), so their azimuth,
// atan2(y, x) in the right-handed z-up LiDAR frame, falls with time; a head
// mounted upside down or another make may turn the other way, and reading
// the sense from the data deskews both the right way round.
#include <string>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel::recordings {

enum class Rotation { Clockwise, CounterClockwise };

/// The sense of rotation the point order shows (points in firing order; an
/// organised cloud's row ends step on to the next row's start, the same way
/// round). Throws std::invalid_argument when the order shows none: fewer
/// than 3 points, or steps that do not add up to most of a turn (a cloud
/// sorted some other way).
Rotation rotation_from_order(const std::vector<LidarPoint>& points);

/// Sets each point's time in [0, period) from its azimuth, counted from the
/// first point's (the first column of each row where the points carry
/// their column, as an organised cloud's do).
void times_from_azimuth(std::vector<LidarPoint>* points, Rotation sense, double period);

const char* to_string(Rotation r);

}  // namespace kestrel::recordings
