# The odometry plugins on real LiDAR data (../shared/real-lidar beside the
# repository; each test skips with a message where it is absent).
kestrel_add_gtest(real_lidar_test SOURCES registration_test.cpp LIBS kestrel_offline kestrel_scanio)
if(TARGET real_lidar_test)
  target_include_directories(real_lidar_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(p kestrel_odometry_mars kestrel_odometry_gicp)
    if(TARGET ${p})
      add_dependencies(real_lidar_test ${p})
    endif()
  endforeach()
endif()
