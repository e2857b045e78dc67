# A real vehicle (docs/vehicle.md): the paper pipeline on a PX4 autopilot in
# OFFBOARD and an Ouster OS0-128, the hardware section aside the same file the
# simulator flies. Run with --realtime. The mission is the first tethered
# hover of the bring-up: take off to 0.8 m, hover, land.
include: paper_pipeline.yaml
name: vehicle_px4
hardware:
  plugin: mavlink
  params:
    connection: serial:///dev/ttyTHS1:921600  # PX4's TELEM2 (MAV_1_MODE Onboard); SITL: udp://:14540
    autopilot: px4
    hover_thrust: 0.38         # PX4's MPC_THR_HOVER for this airframe; adapted in flight
    override_channel: 7        # the safety pilot's takeover switch
    battery_land_percent: 25
lidar:
  plugin: ouster
  params:
    metadata: vehicle/os0-128.json   # GET http://os-SERIAL.local/api/v1/sensor/metadata > vehicle/os0-128.json
    source: udp
    imu: false                       # the autopilot's IMU flies (its attitude is fused from it)
    lidar_mount_xyz: [0.05, 0.0, -0.15]  # the sensor frame in base_link, as measured on the airframe
    lidar_mount_rpy: [0, 0, 0]
supervisor:
  geofence_min: [-5, -5, -0.5]
  geofence_max: [5, 5, 3]
mission:
  name: tethered_hover
  max_time: 120
  tasks:
    - {type: takeoff, altitude: 0.8}
    - {type: hover, duration: 20}
    - {type: land}
