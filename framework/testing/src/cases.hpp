#pragma once
// The cases of each slot (cases_<slot>.cpp), gathered by conformance_cases().
#include <vector>

#include "kestrel/testing/conformance.hpp"

namespace kestrel::testing {

void add_plugin_cases(std::vector<ConformanceCase>& out);
void add_planning_cases(std::vector<ConformanceCase>& out);
void add_odometry_cases(std::vector<ConformanceCase>& out);
void add_mapping_cases(std::vector<ConformanceCase>& out);
void add_estimation_cases(std::vector<ConformanceCase>& out);
void add_tracking_cases(std::vector<ConformanceCase>& out);
void add_control_cases(std::vector<ConformanceCase>& out);

/// "(x, y, z)" for messages.
std::string str(const Vec3& v);

/// A valid vehicle state at rest at `p`, level, at time t.
VehicleState resting_state(const Vec3& p, double t);

}  // namespace kestrel::testing
