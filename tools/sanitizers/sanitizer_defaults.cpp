// Linked into every executable of a sanitizer build (cmake/KestrelSanitize.cmake):
// the runtimes' default options, so that ctest in build-asan/ or build-tsan/,
// a test binary run by hand and a `kestrel run` that a test spawns all read
// the same suppressions (docs/sanitizers.md). An option given in
// ASAN_OPTIONS, TSAN_OPTIONS, UBSAN_OPTIONS or LSAN_OPTIONS still wins: the
// runtimes parse the environment after these.
#ifndef KESTREL_SANITIZER_DIR
#error "KESTREL_SANITIZER_DIR: the folder of the suppressions files"
#endif

#define KESTREL_VISIBLE extern "C" __attribute__((visibility("default"), used))

// halt_on_error=0: every report of a run is printed, and the process still
// exits with 66 at the end, which fails the test.
KESTREL_VISIBLE const char* __tsan_default_options() {
  return "suppressions=" KESTREL_SANITIZER_DIR "/tsan.supp:halt_on_error=0:second_deadlock_stack=1:history_size=4";
}
// intercept_tls_get_addr=0: GCC 12's runtime (and LLVM's before 17) takes a
// dynamic TLS block that malloc placed at sizeof(Glibc_2_19_tls_header)
// modulo 4096 for one with glibc 2.19's header, reads the two words before it
// as the block's bounds, and LeakSanitizer's tracer then dies scanning that
// range at exit ("Tracer caught signal 11", seen at the end of the hung-plugin
// fault scenarios: "DTLS 9 at 0x13d8-0x10000024da"). glibc has had no such
// header since 2.25. Without the interceptor the leak check does not scan the
// plugins' dynamic TLS: a block reachable only from there would be reported,
// never missed.
KESTREL_VISIBLE const char* __asan_default_options() {
  return "detect_leaks=1:check_initialization_order=1:intercept_tls_get_addr=0";
}
KESTREL_VISIBLE const char* __lsan_default_options() {
  return "suppressions=" KESTREL_SANITIZER_DIR "/lsan.supp:print_suppressions=0";
}
// -fno-sanitize-recover makes UB abort; the stack says where.
KESTREL_VISIBLE const char* __ubsan_default_options() {
  return "print_stacktrace=1:halt_on_error=1";
}
