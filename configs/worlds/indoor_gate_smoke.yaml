# The indoor_gate hall under the seed's own conditions (issue 23): a fire has filled
# its upper half with smoke (dense under the roof, 0.3 early returns per metre)
# and left a thinner layer down to the floor near the back wall; otherwise the
# paper's hall of configs/worlds/indoor_gate.yaml (30 m x 20 m x 8 m, a 4 m gate
# in the west wall at y = 10, a person stepping into the doorway).
name: indoor_gate_smoke
ground: {z: 0.0}
bounds: {min: [-20, -10, -0.5], max: [35, 30, 12]}
start: {position: [-8, 10, 0], yaw: 0.0}
poses:
  observation: {position: [16, 10, 2.5], yaw: 0.0}
  doorway: {position: [0, 10, 2.0], yaw: 0.0}
  landing: {position: [-8, 10, 0], yaw: 3.1415927}
objects:
  # The smoke: a dense layer under the roof and a thin one behind the observation pose.
  - smoke: {min: [0.2, 0.2, 4.5], max: [29.8, 19.8, 8.0], return_rate: 0.3, extinction: 0.15}
  - smoke: {min: [18.0, 0.2, 0.0], max: [29.8, 19.8, 4.5], return_rate: 0.05, extinction: 0.03}
  # Walls, 0.3 m thick, 8 m high; the gate (4 m x 4.5 m) in the west wall.
  - wall: {from: [0, 20], to: [0, 0], base: 0, height: 8, thickness: 0.3,
           openings: [{offset: 10, width: 4.0, bottom: 0, top: 4.5}]}
  - wall: {from: [0, 0], to: [30, 0], base: 0, height: 8, thickness: 0.3,
           openings: [{offset: 22, width: 1.0, bottom: 0, top: 2.1}]}   # a side door
  - wall: {from: [30, 0], to: [30, 20], base: 0, height: 8, thickness: 0.3}
  - wall: {from: [30, 20], to: [0, 20], base: 0, height: 8, thickness: 0.3,
           openings: [{offset: 8, width: 2.0, bottom: 3.0, top: 4.5}, {offset: 20, width: 2.0, bottom: 3.0, top: 4.5}]}  # windows
  # Roof.
  - box: {center: [15, 10, 8.1], size: [30.3, 20.3, 0.2], yaw: 0.0}
  # Steel columns on a 10 m grid, and roof trusses.
  - box: {center: [10, 5, 4], size: [0.35, 0.35, 8], yaw: 0.0}
  - box: {center: [20, 5, 4], size: [0.35, 0.35, 8], yaw: 0.0}
  - box: {center: [10, 15, 4], size: [0.35, 0.35, 8], yaw: 0.0}
  - box: {center: [20, 15, 4], size: [0.35, 0.35, 8], yaw: 0.0}
  - box: {center: [10, 10, 7.6], size: [0.3, 20, 0.6], yaw: 0.0}
  - box: {center: [20, 10, 7.6], size: [0.3, 20, 0.6], yaw: 0.0}
  # Shelf racks along the north and south walls and one free-standing row.
  - box: {center: [6, 18.9, 2.0], size: [8, 1.2, 4.0], yaw: 0.0}
  - box: {center: [22, 18.9, 2.5], size: [10, 1.2, 5.0], yaw: 0.0}
  - box: {center: [15, 1.1, 2.0], size: [12, 1.2, 4.0], yaw: 0.0}
  - box: {center: [26, 8, 1.75], size: [1.2, 8, 3.5], yaw: 0.0}
  # Crates, pallets, a machine and a forklift-sized block.
  - box: {center: [5, 4, 0.6], size: [1.2, 1.2, 1.2], yaw: 0.3}
  - box: {center: [6.5, 4.5, 0.4], size: [1.2, 0.8, 0.8], yaw: 0.0}
  - box: {center: [14, 14, 1.1], size: [3.0, 2.0, 2.2], yaw: 0.0}
  - box: {center: [22, 11, 1.0], size: [2.5, 1.2, 2.0], yaw: 0.5}
  - cylinder: {base: [4, 16, 0], radius: 0.6, height: 1.8}   # a tank
  - cylinder: {base: [18, 6, 0], radius: 0.4, height: 1.0}   # a drum
  # Outside: containers and a lamp post on the forecourt, so that the first
  # metres of the flight have structure in view besides the hall's facade.
  - box: {center: [-12, 2, 1.295], size: [6.06, 2.44, 2.59], yaw: 0.0}
  - box: {center: [-14, 18, 1.295], size: [6.06, 2.44, 2.59], yaw: 1.2}
  - cylinder: {base: [-5, 16, 0], radius: 0.12, height: 7.0}
  - box: {center: [-3, 3, 0.5], size: [1.2, 1.0, 1.0], yaw: 0.0}
actors:
  # Walks 6.40 m from beside the gate inside into the doorway in 5.34 s
  # (1.2 m/s), stands there for 13.66 s, then walks 6.40 m away. As in the
  # paper, the person is in the doorway soon after take-off (3.5 s), while
  # the MAV is still about 7 m out: the map marks them and the 1 Hz replan
  # changes the plan beyond the committed part. A person stepping in front of
  # the MAV at the last moment is the trajectory guard's case
  # (configs/faults/wall_appears.yaml), not this experiment.
  - name: person
    radius: 0.3
    height: 1.8
    waypoints:
      - {t: 0.0, position: [4, 15, 0]}
      - {t: 5.34, position: [0, 10, 0]}
      - {t: 19.0, position: [0, 10, 0]}
      - {t: 24.34, position: [4, 5, 0]}
