#pragma once
// Boundary checks of an estimator's inputs, shared by every estimation
// plugin: what is wrong with a sample, or an empty string if nothing is. The
// filters reject and count bad inputs rather than throwing: a flight does not
// stop for one bad IMU sample.
#include <string>

#include "kestrel/types.hpp"

namespace kestrel::estimation {

/// `needs_orientation`: the filter uses the flight controller's fused attitude
/// and cannot run on a bare IMU (ImuSample::has_orientation false).
std::string check_imu(const ImuSample& imu, bool needs_orientation);
std::string check_odometry(const OdometryEstimate& odom);

/// True if C is finite, symmetric and positive definite.
bool is_covariance(const Mat6& C);

/// What is wrong with an input stamped t, given the newest input's stamp, the
/// clock `now` (NaN if unknown), the history kept and how far ahead of the
/// clock a stamp may be; empty if nothing.
std::string check_stamp(double t, double newest, double now, double history_length, double max_future);

/// The covariance C with every variance below sigma^2 raised to it, along C's
/// own axes: a direction reported as weak keeps its large variance. Scan
/// registration reports sub-millimetre position sigmas for poses really off
/// by several millimetres; the filters floor what they take from it.
Mat3 covariance_floor(const Mat3& C, double sigma);

}  // namespace kestrel::estimation
