# libkestrel_sim: worlds, ray casting, sensor models, MAV dynamics (see issue 3).
# Static (position independent) so the sim hardware plugin and tests carry it along.
find_package(embree 3 CONFIG REQUIRED)

add_library(kestrel_sim STATIC
  src/world_spec.cpp
  src/world.cpp
  src/world_io.cpp
  src/mesh_io.cpp
  src/mesh_text.cpp
  src/mesh_ply_header.cpp
  src/mesh_ply.cpp
  src/mesh_obj.cpp
  src/mesh_stl.cpp
  src/world_generator.cpp
  src/worlds/mesh_builder.cpp
  src/worlds/terrain.cpp
  src/worlds/rubble.cpp
  src/worlds/forest_yard.cpp
  src/worlds/tunnel.cpp
  src/worlds/smoke_hall.cpp
  src/lidar.cpp
  src/attitude_filter.cpp
  src/imu.cpp
  src/gnss.cpp
  src/dynamics.cpp
  src/quad_mixer.cpp
  src/flight_controller.cpp
  src/rigid_body.cpp
  src/simulator.cpp
)
add_library(Kestrel::sim ALIAS kestrel_sim)
target_include_directories(kestrel_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Header-only parts of the framework (types, ground_truth): no link to the framework library.
target_include_directories(kestrel_sim PUBLIC ${CMAKE_SOURCE_DIR}/framework/plugin/include)
target_link_libraries(kestrel_sim PUBLIC Eigen3::Eigen PRIVATE embree yaml-cpp)
kestrel_warnings(kestrel_sim)

if(KESTREL_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
  add_subdirectory(test)
endif()
if(KESTREL_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
