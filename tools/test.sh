#!/usr/bin/env bash
# The README's test command: set up, build, run the whole suite.
#   tools/test.sh              the suite, then the bounded fuzz run
#   tools/test.sh --sanitize   and then CI's sanitizer subsets (tools/sanitize.sh,
#                              docs/sanitizers.md): ASan + UBSan, then TSan
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
for a in "$@"; do
  case "$a" in
    --sanitize) sanitize=1 ;;
    *) echo "usage: tools/test.sh [--sanitize]" >&2; exit 2 ;;
  esac
done
tools/setup.sh
tools/build.sh
(cd "${KESTREL_BUILD:-build}" && ctest -j2 --output-on-failure --timeout 900)
# Then a bounded fuzz run (docs/fuzzing.md): each target for
# KESTREL_FUZZ_SECONDS (30 s by default, two at a time, about 10 minutes with
# the clang build); 0 skips it. `mesh` runs since Kestrel reads meshes itself
# instead of through VTK's crashing readers. Not `pcd`: after about 116k
# executions in CI, ASan's allocator found its own metadata overwritten (a
# write out of bounds inside PCL's PCD reader, which is not instrumented, on
# some earlier input; docs/fuzzing.md). Until that input is found it would
# fail a run at random; tools/fuzz.sh still runs it. Nor `ply`: PCL's PLY
# reader asserts (aborts) on an obj_info header line it cannot parse
# (tests/fuzz/known_crashes/ply_pcl_obj_info_assert.ply, reproducible), found
# after about 200k executions; the header check must refuse it first.
if [ "${KESTREL_FUZZ_SECONDS:-30}" -gt 0 ]; then
  KESTREL_FUZZ_JOBS=${KESTREL_FUZZ_JOBS:-2} tools/fuzz.sh "${KESTREL_FUZZ_SECONDS:-30}" \
    config world mesh kitti_bin recording foxglove
fi
# The sanitizer builds (build-asan/, build-tsan/) and CI's subset of the
# suite under each: about 20 minutes with a warm ccache (docs/sanitizers.md).
if [ "$sanitize" -eq 1 ]; then
  tools/sanitize.sh asan tsan
fi
