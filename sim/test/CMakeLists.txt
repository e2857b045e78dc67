kestrel_add_gtest(sim_test
  SOURCES
    test_world_geometry.cpp
    test_world_io.cpp
    test_lidar.cpp
    test_imu.cpp
    test_attitude_filter.cpp
    test_lidar_artefacts.cpp
    test_dynamics.cpp
    test_rigid_body.cpp
    test_simulator.cpp
    test_mesh_worlds.cpp
    test_mesh_readers.cpp
    test_mesh_errors.cpp
  LIBS kestrel_sim)
