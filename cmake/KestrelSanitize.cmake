# The sanitizer builds (KESTREL_SANITIZE, docs/sanitizers.md): the CMake
# presets `asan` (AddressSanitizer + UBSan, with LeakSanitizer) and `tsan`
# (ThreadSanitizer). Every target of the project is instrumented, tests and
# plugins alike; the third-party libraries from Debian are not (the
# suppressions in tools/sanitizers/ say what that costs under TSan).
# GCC, the project's compiler, with its own runtimes (libasan, libubsan,
# libtsan): they link into shared libraries and dlopen()ed plugins as well.
set(_kestrel_san_flags -fsanitize=${KESTREL_SANITIZE} -fno-omit-frame-pointer -g)
if(KESTREL_SANITIZE MATCHES "undefined")
  # A UB report is a test failure, not a line in the log that passes.
  list(APPEND _kestrel_san_flags -fno-sanitize-recover=undefined)
endif()
if(KESTREL_SANITIZE MATCHES "thread")
  # GCC warns that TSan does not model std::atomic_thread_fence; Kestrel has
  # none (a fence would be a false report, docs/sanitizers.md), so the warning
  # comes only from headers of libraries.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND _kestrel_san_flags -Wno-tsan)
  endif()
endif()
add_compile_options(${_kestrel_san_flags})
add_link_options(-fsanitize=${KESTREL_SANITIZE})
message(STATUS "Kestrel: sanitizers ${KESTREL_SANITIZE}")

# The runtimes' default options (the suppressions files of tools/sanitizers/),
# compiled into every executable; shared libraries and plugins do not need
# them (the executable's definitions are the ones the runtimes find).
add_library(kestrel_sanitizer_defaults OBJECT ${PROJECT_SOURCE_DIR}/tools/sanitizers/sanitizer_defaults.cpp)
target_compile_definitions(kestrel_sanitizer_defaults PRIVATE
  KESTREL_SANITIZER_DIR="${PROJECT_SOURCE_DIR}/tools/sanitizers")
link_libraries("$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:kestrel_sanitizer_defaults>")
