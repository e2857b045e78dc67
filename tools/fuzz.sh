#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, docs/fuzzing.md) with clang into
# build-fuzz/ and runs each for SECONDS (default 60) from its seeds in
# tests/fuzz/<target>/. Prints the executions per target; fails on any crash,
# sanitizer report, hang (a run over 10 s), leak or allocation beyond the
# limits below. Crashing inputs are kept in out/fuzz/<target>-crash-*.
#   tools/fuzz.sh [SECONDS] [TARGET...]     KESTREL_FUZZ_JOBS=2: two targets at a time
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
BUILD=build-fuzz  # the preset's folder
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
if [ ! -f "$BUILD/CMakeCache.txt" ] || { [ ! -f "$BUILD/Makefile" ] && [ ! -f "$BUILD/build.ninja" ]; }; then
  cmake --preset fuzz >/dev/null
fi
nice -n 10 cmake --build "$BUILD" -j"${KESTREL_JOBS:-2}" --target kestrel_fuzzers | grep -v '^\[' || true
[ -x "$BUILD/fuzz/config_fuzzer" ] || { echo "fuzz: the build failed" >&2; exit 1; }

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$BUILD"/fuzz/*_fuzzer; do targets+=("$(basename "$f" _fuzzer)"); done
fi
out=out/fuzz
mkdir -p "$out"
# 512 MB for one allocation is far beyond what any seed needs (a real sweep
# is a few MB), so a header's claim that gets through shows up at once.
run() {
  local t=$1 corpus
  corpus=$(mktemp -d)  # what the run adds; the committed seeds stay as they are
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  local rc=0
  nice -n 10 "$BUILD/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=512 -print_final_stats=1 -artifact_prefix="$out/$t-" "${dict[@]}" \
    "$corpus" "tests/fuzz/$t" >"$out/$t.log" 2>&1 || rc=$?
  rm -rf "$corpus"
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log" | tail -1)
  if [ "$rc" -eq 0 ]; then
    printf 'fuzz: %-10s %10s executions in %s s\n' "$t" "${execs:-?}" "$seconds"
  else
    printf 'fuzz: %-10s FAILED (exit %s) after %s executions: see %s\n' "$t" "$rc" "${execs:-?}" "$out/$t.log"
    grep -m3 -E 'ERROR|SUMMARY|unclear|Test unit written' "$out/$t.log" | sed 's/^/fuzz:   /' || true
  fi
  return "$rc"
}
failed=0
jobs=${KESTREL_FUZZ_JOBS:-1}
pids=()
for t in "${targets[@]}"; do
  run "$t" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$jobs" ]; then
    wait "${pids[0]}" || failed=1
    pids=("${pids[@]:1}")
  fi
done
for p in "${pids[@]}"; do wait "$p" || failed=1; done
[ "$failed" -eq 0 ] || { echo "fuzz: a target failed" >&2; exit 1; }
