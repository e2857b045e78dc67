name: seed_boxes
ground: {z: 0.0}
bounds: {min: [-10, -10, -1], max: [10, 10, 6]}
start: {position: [0, 0, 0.2], yaw: 0.5}
poses: {goal: {position: [5, 5, 1.5], yaw: 1.57}}
objects:
  - box: {center: [2, 0, 1], size: [1, 2, 2], yaw: 0.3}
  - cylinder: {base: [-3, 2, 0], radius: 0.4, height: 3}
  - wall: {from: [-5, -5], to: [5, -5], base: 0, height: 4, thickness: 0.3,
           openings: [{offset: 4, width: 2, bottom: 0, top: 2.5}]}
  - glass: {center: [0, 4, 1], size: [2, 0.02, 2], yaw: 0, reflectance: 0.1}
  - smoke: {min: [-2, -2, 0], max: [2, 2, 3], return_rate: 0.2, extinction: 0.5}
  - mesh: {file: tri.obj, position: [1, 1, 0], yaw: 0.1, scale: 2}
actors:
  - {name: person, radius: 0.3, height: 1.8,
     waypoints: [{t: 0, position: [1, 1, 0]}, {t: 5, position: [3, 1, 0]}]}
