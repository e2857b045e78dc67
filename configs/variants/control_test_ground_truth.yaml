# The control experiment with the simulator's ground-truth odometry (1 cm
# noise) in place of MARS, and the simulator's ideal sensors
# (profiles/ideal.yaml: a fused attitude 0.2 deg off, no vibration): isolates
# control and tracking, which tests/missions/control_test_flight_test.cpp
# holds to the paper's figures (0.1 m). With the realistic profile's flight
# controller (a 2 deg attitude error, the frame's vibration) the same flight
# overshoots by up to 0.135 m and holds within 0.146 m (docs/simulator.md).
include: [../control_test.yaml, ../profiles/ideal.yaml]
odometry:
  plugin: ground_truth
  latency: 0.05
  params:
    position_noise: 0.01
