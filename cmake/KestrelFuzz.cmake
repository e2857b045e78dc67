# The fuzz build (KESTREL_FUZZ, docs/fuzzing.md). libFuzzer ships with clang
# only, so GCC is refused here rather than failing at the first link.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "KESTREL_FUZZ needs clang: configure with the preset (cmake --preset fuzz) "
                      "or -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

# The fuzzers need the parser libraries, not the flight stack: no tests,
# benchmarks or plugins but the replay and ouster plugins' folders (their readers
# are targets). These shadow the cache options for this build only.
set(KESTREL_BUILD_TESTS OFF)
set(KESTREL_BUILD_BENCH OFF)
set(KESTREL_ONLY_PLUGINS "hardware/replay;hardware/ouster")

# Every library is instrumented for coverage (fuzzer-no-link) and checked by
# AddressSanitizer and UBSan; only the fuzz executables link libFuzzer's
# main (tests/fuzz). UB aborts instead of printing and going on, so the
# fuzzer counts it as a crash.
set(KESTREL_SANITIZE address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${KESTREL_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=${KESTREL_SANITIZE})
