find_package(benchmark REQUIRED)
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE kestrel_sim benchmark::benchmark)
target_compile_definitions(bench_sim PRIVATE KESTREL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
kestrel_warnings(bench_sim)

# Pictures of worlds and scans for the docs (tools/report/world_pictures.sh).
add_executable(world_picture ${CMAKE_CURRENT_SOURCE_DIR}/../tools/world_picture.cpp)
target_link_libraries(world_picture PRIVATE kestrel_sim)
set_target_properties(world_picture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
kestrel_warnings(world_picture)
