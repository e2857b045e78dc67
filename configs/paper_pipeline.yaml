# The paper's pipeline (ICUAS 2021, Fig. 2) on the simulated vehicle: MARS
# LiDAR odometry, windowed voxel occupancy mapping, error-state EKF, state-lattice A*,
# waypoint sampler, time-optimal MPC. Nothing reads ground truth.
# The mission files include this and add a world and a mission.
# The simulator is the realistic one (issue 23, item 6): an OS0-128's
# artefacts, a flight controller's attitude; profiles/ideal.yaml undoes it.
include: profiles/realistic.yaml
seed: 7
rates: {scan: 10, imu: 50, estimator: 50, planner: 1, tracker: 10, controller: 50}
hardware:
  plugin: sim
odometry:
  plugin: mars
  latency: 0.05        # the paper's odometry keeps up with the 10 Hz LiDAR
mapping:
  plugin: voxel_window
  latency: 0.1         # a sweep's map is out with the next sweep (10 Hz); mapping runs beside the next odometry
  params:
    resolution: 0.25   # paper 3.D
    window_scans: 30   # N = 30
estimation:
  plugin: eskf         # error-state EKF (issue 29): the paper's ekf takes the FC attitude as the truth
tracking:
  plugin: waypoint_sampler
  params:
    dt: 0.1            # paper 3.G
    t0: 1.0
planning:
  plugin: lattice
  latency: 1.0         # t_plan: replanning starts this far ahead of the current waypoint (paper: plans < 1 s, 1 Hz)
  params:
    tau: 0.5           # ICRA 2021 defaults
    u_max: 2.0
    rho: 16
    v_max: 1.0         # the ICUAS flights' speed limit
    heuristic_weight: 1.2  # weighted A* (cost within 1.2x of optimal): plain A* floods the obstacle-cost plateau; see plugins/planning/lattice/README.md
    vertical_cost: 4.0     # per metre climbed or descended (not in the paper): with a per-axis v_max climbing is free, and plans detoured metres above the goal
control:
  plugin: time_optimal
supervisor:
  # MARS's covariance is calibrated (NEES on simulated pairs): a degenerate
  # sweep whose position sd stays within 5 cm along its weak axis still
  # localizes, and only the others count towards degenerate_timeout (tunnel
  # spells that stayed on track: 0.02 m median; one that drifted 48 m:
  # 0.10-0.14 m; docs/faults.md). The figure belongs to MARS: with an
  # odometry whose covariance is not calibrated (gicp reports its last
  # stage's information as it is) set it to 0, so every degenerate sweep counts.
  degenerate_sd: 0.05
timing:
  charge: fixed        # bit-exact runs; `measured` charges real compute time
recorder:
  scan_decimation: 10
