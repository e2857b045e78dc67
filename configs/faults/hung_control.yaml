# The controller's step does not return for 8 s of wall time, 12 s into the
# flight: the flight loop stalls, and every failsafe of the supervisor with
# it. Expected: the loop's watchdog (supervisor.watchdog_timeout_simulated, 5 s here) hands
# the vehicle to the hardware's own failsafe (the simulated flight
# controller: level, hover 2 s, descend, motors off on touchdown); when the
# loop comes back it raises loop_stalled -> land, and follows the vehicle
# down -> disarm. No collision.
include: base.yaml
name: fault_hung_control
faults:
  - {type: plugin_hang, slot: control, at: 12.0, hang: 8.0}
supervisor:
  watchdog_timeout_simulated: 5  # the real-time default: a simulated clock's 30 s would outlast the hang
