#!/usr/bin/env bash
# The README's test command: set up, build, run the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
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
# fail a run at random; tools/fuzz.sh still runs it. `ply` is back: the
# header check refuses control characters before PCL's PLY parser asserts on
# them (tests/fuzz/known_crashes/ply_pcl_obj_info_assert.ply); 281k
# executions in 120 s found nothing more.
if [ "${KESTREL_FUZZ_SECONDS:-30}" -gt 0 ]; then
  KESTREL_FUZZ_JOBS=${KESTREL_FUZZ_JOBS:-2} tools/fuzz.sh "${KESTREL_FUZZ_SECONDS:-30}" \
    config world mesh ply kitti_bin recording foxglove
fi
