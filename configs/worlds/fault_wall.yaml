# The control test's yard (control_test.yaml) with a wall that rises across
# the path of configs/faults/wall_appears.yaml: seven posts 1 m wide, side by
# side across y in [-3.5, 3.5] at x = 8.5, 10 m high (the lattice likes to fly
# high, away from the ground's obstacle cost, so the wall must be taller than
# that to be in the way), coming up out of the ground between t = 9 s and 9.5 s
# while the vehicle flies east.
# (Generated from control_test.yaml; keep the two yards alike.)
name: fault_wall
ground: {z: 0.0}
bounds:
  min: [-30, -30, -0.5]
  max: [30, 30, 15]
start:
  position: [0, 0, 0]
  yaw: 0.0
poses:
  yard_centre:
    position: [0, 0, 2.0]
    yaw: 0.0
objects:
- box:
    center: [24, 22, 6]
    size: [20, 16, 12]
    yaw: 0.0
- box:
    center: [-14, 10, 1.295]
    size: [6.06, 2.44, 2.59]
    yaw: 0.0
- box:
    center: [-14, 10, 3.885]
    size: [6.06, 2.44, 2.59]
    yaw: 0.0
- box:
    center: [-14, 13, 1.295]
    size: [6.06, 2.44, 2.59]
    yaw: 0.0
- box:
    center: [12, -15, 1.295]
    size: [6.06, 2.44, 2.59]
    yaw: 0.6
- box:
    center: [-18, -14, 1.295]
    size: [12.19, 2.44, 2.59]
    yaw: -0.3
- wall:
    from: [-25, -22]
    to: [25, -22]
    base: 0
    height: 2.0
    thickness: 0.05
    openings:
    - {offset: 30, width: 4, bottom: 0, top: 2.0}
- wall:
    from: [-25, -22]
    to: [-25, 5]
    base: 0
    height: 2.0
    thickness: 0.05
- cylinder:
    base: [-20, -22, 0]
    radius: 0.05
    height: 2.2
- cylinder:
    base: [-10, -22, 0]
    radius: 0.05
    height: 2.2
- cylinder:
    base: [0, -22, 0]
    radius: 0.05
    height: 2.2
- cylinder:
    base: [10, -22, 0]
    radius: 0.05
    height: 2.2
- cylinder:
    base: [20, -22, 0]
    radius: 0.05
    height: 2.2
- cylinder:
    base: [8, 8, 0]
    radius: 0.12
    height: 8.0
- cylinder:
    base: [-8, -6, 0]
    radius: 0.12
    height: 8.0
- cylinder:
    base: [15, 2, 0]
    radius: 0.25
    height: 3.0
- cylinder:
    base: [15, 2, 3.0]
    radius: 2.0
    height: 4.0
- box:
    center: [4, 16, 1.1]
    size: [5.5, 2.1, 2.2]
    yaw: 0.2
- box:
    center: [-6, 18, 0.6]
    size: [1.2, 1.0, 1.2]
    yaw: 0.0
- box:
    center: [-4.5, 18, 0.4]
    size: [1.2, 1.0, 0.8]
    yaw: 0.1
- box:
    center: [10, 20, 0.5]
    size: [6, 0.4, 1.0]
    yaw: 0.0
actors:
- name: wall_0
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, -3.0, -10.0]
  - t: 9.0
    position: [8.5, -3.0, -10.0]
  - t: 9.5
    position: [8.5, -3.0, 0.0]
- name: wall_1
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, -2.0, -10.0]
  - t: 9.0
    position: [8.5, -2.0, -10.0]
  - t: 9.5
    position: [8.5, -2.0, 0.0]
- name: wall_2
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, -1.0, -10.0]
  - t: 9.0
    position: [8.5, -1.0, -10.0]
  - t: 9.5
    position: [8.5, -1.0, 0.0]
- name: wall_3
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, 0.0, -10.0]
  - t: 9.0
    position: [8.5, 0.0, -10.0]
  - t: 9.5
    position: [8.5, 0.0, 0.0]
- name: wall_4
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, 1.0, -10.0]
  - t: 9.0
    position: [8.5, 1.0, -10.0]
  - t: 9.5
    position: [8.5, 1.0, 0.0]
- name: wall_5
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, 2.0, -10.0]
  - t: 9.0
    position: [8.5, 2.0, -10.0]
  - t: 9.5
    position: [8.5, 2.0, 0.0]
- name: wall_6
  radius: 0.5
  height: 10.0
  waypoints:
  - t: 0
    position: [8.5, 3.0, -10.0]
  - t: 9.0
    position: [8.5, 3.0, -10.0]
  - t: 9.5
    position: [8.5, 3.0, 0.0]
