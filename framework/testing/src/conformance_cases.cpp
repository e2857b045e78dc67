#include <sstream>

#include "cases.hpp"

namespace kestrel::testing {

std::string str(const Vec3& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

VehicleState resting_state(const Vec3& p, double t) {
  VehicleState s;
  s.t = t;
  s.position = p;
  s.valid = true;
  return s;
}

std::vector<ConformanceCase> conformance_cases(const std::string& slot) {
  if (!is_slot(slot)) throw std::invalid_argument("'" + slot + "' is not a slot");
  std::vector<ConformanceCase> out;
  add_plugin_cases(out);
  // The hardware slot's contract is the vehicle's: the every-slot cases only.
  if (slot == "planning") add_planning_cases(out);
  if (slot == "odometry") add_odometry_cases(out);
  if (slot == "mapping") add_mapping_cases(out);
  if (slot == "estimation") add_estimation_cases(out);
  if (slot == "tracking") add_tracking_cases(out);
  if (slot == "control") add_control_cases(out);
  return out;
}

}  // namespace kestrel::testing
