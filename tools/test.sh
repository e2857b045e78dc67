#!/usr/bin/env bash
# The README's test command: set up, build, run the whole suite, then the
# bounded fuzz run, then CI's sanitizer subsets (tools/sanitize.sh,
# docs/sanitizers.md: ASan + UBSan, then TSan) as far as the time budget
# allows: CI has 90 minutes, and a sanitizer build after a change to a
# framework header is a long one.
#   tools/test.sh                 all of it; a subset that would not fit in
#                                 KESTREL_TEST_BUDGET_MIN (60) minutes of the
#                                 whole command is skipped, one that runs over
#                                 it stopped, and either is said at the end
#   tools/test.sh --sanitize      the sanitizer subsets whatever the budget
#   tools/test.sh --no-sanitize   none
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=budget
for a in "$@"; do
  case "$a" in
    --sanitize) sanitize=always ;;
    --no-sanitize) sanitize=never ;;
    *) echo "usage: tools/test.sh [--sanitize|--no-sanitize]" >&2; exit 2 ;;
  esac
done
tools/setup.sh
tools/build.sh
(cd "${KESTREL_BUILD:-build}" && ctest -j2 --output-on-failure --timeout 900)
# Then a bounded fuzz run (docs/fuzzing.md): each target for
# KESTREL_FUZZ_SECONDS (30 s by default, two at a time, about 10 minutes with
# the clang build); 0 skips it. `mesh` and `pcd` run since Kestrel reads
# meshes and PCD files itself instead of through VTK's crashing readers and
# PCL's PCD reader (heap corruption once seen behind it, uninstrumented;
# docs/fuzzing.md). `ply` is back: the header check refuses control
# characters before PCL's PLY parser asserts on them
# (tests/fuzz/known_crashes/ply_pcl_obj_info_assert.ply); 281k executions
# in 120 s found nothing more.
if [ "${KESTREL_FUZZ_SECONDS:-30}" -gt 0 ]; then
  KESTREL_FUZZ_JOBS=${KESTREL_FUZZ_JOBS:-2} tools/fuzz.sh "${KESTREL_FUZZ_SECONDS:-30}" \
    config world mesh pcd ply kitti_bin recording foxglove ouster
fi
# The sanitizer builds (build-asan/, build-tsan/) and CI's subset of the
# suite under each: about 5 and 7-18 minutes with a warm ccache
# (docs/sanitizers.md). Under the budget, a subset starts only with at least
# its `need` minutes left and is stopped when the budget is spent: a report
# fails the run, the clock does not.
budget_s=$(( ${KESTREL_TEST_BUDGET_MIN:-60} * 60 ))
not_run=()
for preset in asan tsan; do
  [ "$sanitize" = never ] && break
  need_min=$([ "$preset" = asan ] && echo 15 || echo 25)
  left_s=$(( budget_s - SECONDS ))
  if [ "$sanitize" = always ]; then
    tools/sanitize.sh "$preset"
  elif [ "$left_s" -lt $(( need_min * 60 )) ]; then
    not_run+=("$preset (skipped: $(( left_s / 60 )) of the $(( need_min )) minutes it needs left)")
  else
    rc=0
    timeout --foreground "$left_s" tools/sanitize.sh "$preset" || rc=$?
    if [ "$rc" -eq 124 ]; then not_run+=("$preset (stopped at the budget, after $(( left_s / 60 )) minutes)")
    elif [ "$rc" -ne 0 ]; then exit "$rc"; fi
  fi
done
if [ ${#not_run[@]} -gt 0 ]; then
  echo "tools/test.sh: sanitizer subsets not completed within ${KESTREL_TEST_BUDGET_MIN:-60} minutes: ${not_run[*]}"
  echo "  (tools/test.sh --sanitize or tools/sanitize.sh runs them whatever the time)"
fi
