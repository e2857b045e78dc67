#pragma once
// KESTREL_TO_HOT marks the solver's hot functions, which are compiled twice on
// x86-64 with GCC: for the baseline ISA and for x86-64-v3 (AVX2 and FMA: fused
// multiply-adds cut the instructions of the polynomial evaluations by about
// a fifth), the version chosen at load time by the CPU (an ifunc). `flatten`
// pulls everything they call into the clone, so none of it runs as baseline
// code. Elsewhere there is one build (aarch64 has FMA in its baseline).
// Results differ between the two builds by roundoff only.
// (Define KESTREL_TO_HOT empty on the command line to build the baseline only.)
// Not under GCC's sanitizers (docs/sanitizers.md): the ifunc's resolver runs
// while the dynamic linker relocates the plugin, and its instrumentation calls
// the sanitizer's runtime through a PLT entry not yet relocated (a SEGV when
// the plugin is dlopen()ed, seen under TSan).
#ifdef KESTREL_TO_HOT
#elif defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__) && \
    !defined(__SANITIZE_ADDRESS__)
#define KESTREL_TO_HOT [[gnu::target_clones("arch=x86-64-v3", "default"), gnu::flatten]]
#else
#define KESTREL_TO_HOT
#endif
