// Key functions of the slot interfaces: their vtables and typeinfo are emitted
// here, once, so every plugin shares them (dynamic_cast across RTLD_LOCAL libraries).
#include "kestrel/slots.hpp"

namespace kestrel {
Plugin::~Plugin() = default;
Hardware::~Hardware() = default;
Odometry::~Odometry() = default;
Mapping::~Mapping() = default;
Estimation::~Estimation() = default;
Planner::~Planner() = default;
Tracker::~Tracker() = default;
Controller::~Controller() = default;
}  // namespace kestrel
