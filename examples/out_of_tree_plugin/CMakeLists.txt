# An out-of-tree Kestrel plugin: a folder, a source file, a few lines of CMake.
# Build:   cmake -S . -B build -DCMAKE_PREFIX_PATH=<kestrel install prefix> && cmake --build build
# Test:    ctest --test-dir build     (the control slot's conformance suite)
# Install: cmake --install build --prefix <prefix>   (into <prefix>/lib/kestrel/plugins)
# Use:     KESTREL_PLUGIN_PATH=$PWD/build/plugins kestrel plugins
cmake_minimum_required(VERSION 3.22)
project(kestrel_level_hover CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Kestrel REQUIRED)
kestrel_add_plugin(level_hover control SOURCES level_hover.cpp)
enable_testing()
kestrel_add_conformance_test(level_hover control)
