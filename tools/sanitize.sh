#!/usr/bin/env bash
# Builds the project under a sanitizer (the CMake presets asan and tsan,
# docs/sanitizers.md) and runs tests there.
#   tools/sanitize.sh [asan|tsan]...        CI's subset of each (default: both)
#   tools/sanitize.sh --all [asan|tsan]...  the whole suite: every target, every test
# Fails on a failing test; every sanitizer report fails its test (ASan, UBSan
# and LSan abort or exit non-zero, TSan exits 66), and the reports are kept in
# out/sanitize/<preset>/ and counted at the end. Suppressions: tools/sanitizers/.
set -euo pipefail
cd "$(dirname "$0")/.."
all=0
presets=()
for a in "$@"; do
  case "$a" in
    --all) all=1 ;;
    asan | tsan) presets+=("$a") ;;
    *) echo "usage: tools/sanitize.sh [--all] [asan|tsan]..." >&2; exit 2 ;;
  esac
done
[ ${#presets[@]} -gt 0 ] || presets=(asan tsan)
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

# CI's subsets (docs/sanitizers.md says why these). TSan: the threads of
# Kestrel's own code: the flight loop's slot workers, its watchdog and the
# recorder (a real flight: Executive.*, FaultScenarioHang), the plugins' pool
# and the Context contract, the live console's server and the MCAP log's
# worker (the node clients of tests/js and AsyncObserver), MARS's workers and
# the map's snapshots queried on two threads while the mapping thread inserts
# (the conformance suite on voxel_window, mapping.concurrent.*).
# The flights (the node clients' and FaultScenarioHang's) load the paper
# pipeline's plugins: they are built too (a clean clone has none; found by
# running the subset there).
tsan_targets=(kestrel kestrel_conformance framework_executive_test framework_slot_worker_test telemetry_test mars_test
  odometry_plugins_test fault_scenarios_test kestrel_hardware_sim kestrel_odometry_mars kestrel_odometry_ground_truth
  kestrel_mapping_voxel_window kestrel_estimation_eskf kestrel_planning_lattice kestrel_tracking_waypoint_sampler
  kestrel_control_time_optimal)
tsan_tests='^(Executive\.|SlotWorker\.|WorkerPool\.|LoopWatchdog\.|ContextThreads\.|AsyncObserver\.|telemetry_js_|MarsOdometry\.|All/OdometryPlugins\.|FaultScenarioHang\.|conformance_mapping_voxel_window$)'
# Six of MARS's tests are left out of CI (317 s under TSan, a third of the
# subset's time): longer sequences through the same worker pool and sweep
# stream that the kept ones run (EstimatesDoNotDependOnTheNumberOfWorkers,
# StreamedSweepsGiveTheSameEstimatesBitForBit); --all runs them.
tsan_skip='_NOT_BUILT$|^MarsOdometry\.(TracksShortFlightInRoom|CovarianceMatchesTheErrorsInFlight|EarlyExitReachesThePoseOfAllRounds|GyroPredictsAHardYaw|DeskewedWallIsFlat|ImuTiltPriorActsOnRollAndPitch)$'

# ASan + UBSan: the framework's own tests (config and its includes, params,
# the loader on broken plugins, supervisor, recorder and its reader, the
# executive's 17 flights on the test plugins, the slot workers and the pool),
# the telemetry's encoders and client messages, MARS's core, and the MAVLink
# codec's parser of bytes off a link (its gtest and, through mavlink_probe,
# node-mavlink's frames). Not the plugins' flights (their build alone would
# take longer than CI has left on a cold ccache): --all runs them.
asan_targets=(framework_params_test framework_loader_test framework_config_test framework_supervisor_test
  framework_recorder_test framework_executive_test framework_slot_worker_test telemetry_test mars_test
  mavlink_codec_test mavlink_probe mavlink_autopilot_test)
asan_tests='.'
# The conformance suite's tests (conformance_*), the PX4 and ArduPilot
# stand-ins' flights (mavlink_autopilot_js, mavlink_ardupilot_js) and
# `kestrel plugins` listing ouster run the CLI on plugins this subset does
# not build: left out with the flights.
asan_skip='_NOT_BUILT$|^framework_|^missions_|^telemetry_js_|_flight_test$|^conformance_|^mavlink_(autopilot|ardupilot)_js$|^ouster_listed_by_kestrel_plugins$'

# A test may take 900 s (a flight under TSan runs 5-15 times slower than in build/).
out=out/sanitize
failed=0
for p in "${presets[@]}"; do
  build=build-$p
  if [ ! -f "$build/CMakeCache.txt" ] || { [ ! -f "$build/Makefile" ] && [ ! -f "$build/build.ninja" ]; }; then
    cmake --preset "$p" >/dev/null
  fi
  targets_var=${p}_targets[@]
  tests_var=${p}_tests
  skip_var=${p}_skip
  target_args=()
  regex=()
  if [ "$all" -eq 0 ]; then
    for t in "${!targets_var}"; do target_args+=(--target "$t"); done
    regex=(-R "${!tests_var}" -E "${!skip_var}")
  fi
  t0=$(date +%s)
  nice -n 10 cmake --build "$build" -j"${KESTREL_JOBS:-2}" "${target_args[@]}" | grep -v '^\[' || true
  t1=$(date +%s)
  rm -rf "${out:?}/$p"
  mkdir -p "$out/$p"
  # Reports go to files (one per process that had one) as well as failing the test.
  logs=$PWD/$out/$p/report
  rc=0
  (
    export ASAN_OPTIONS="log_path=$logs${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
    export UBSAN_OPTIONS="log_path=$logs${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
    export TSAN_OPTIONS="log_path=$logs${TSAN_OPTIONS:+:$TSAN_OPTIONS}"
    cd "$build" && ctest -j"${KESTREL_JOBS:-2}" --output-on-failure --timeout 900 "${regex[@]}" \
      --output-log "$PWD/../$out/$p/ctest.log" >/dev/null
  ) || rc=$?
  t2=$(date +%s)
  reports=0
  if compgen -G "$logs.*" >/dev/null; then
    reports=$(cat "$logs".* | grep -cE '^(WARNING: ThreadSanitizer|==[0-9]+==ERROR: (Address|Leak)Sanitizer|.*runtime error:)' || true)
  fi
  summary=$(grep -E 'tests passed|tests failed' "$out/$p/ctest.log" | tail -1)
  printf 'sanitize: %s: build %d s, tests %d s: %s; %d sanitizer reports (%s)\n' \
    "$p" $((t1 - t0)) $((t2 - t1)) "$summary" "$reports" "$out/$p/"
  if [ "$rc" -ne 0 ] || [ "$reports" -ne 0 ]; then
    failed=1
    grep -A100 'The following tests FAILED' "$out/$p/ctest.log" | sed 's/^/sanitize:   /' || true
    for f in "$logs".*; do [ -f "$f" ] && sed -n '1,40p' "$f" | sed 's/^/sanitize:   /'; done
  fi
done
[ "$failed" -eq 0 ] || { echo "sanitize: a test failed or a sanitizer reported" >&2; exit 1; }
