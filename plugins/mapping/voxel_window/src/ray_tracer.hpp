#pragma once
// The ray walk of the paper's free-space update (3.D): the 3D DDA of dda.hpp
// written out for the local grid, in a scalar form and an AVX-512 form that
// walks eight rays at once. Both visit exactly the voxels dda_traverse
// visits (same arithmetic, same tie-breaking), mark every voxel not yet
// marked in this scan's visited bitmap and report it. The history update
// that follows (VoxelWindowMap::count_misses) takes the marked voxels from
// the bitmap, in slot order, and only the number of reported ones from the
// walks. The bitmap holds one bit per slot (512 KiB at the default extent):
// it stays in the L2 cache, where the per-slot stamps (4 MiB) and histories
// (32 MiB) do not, and most visits near the sensor only read it. Internal
// to the voxel_window core.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "kestrel/mapping/local_grid.hpp"
#include "kestrel/types.hpp"

namespace kestrel {
namespace mapping {

/// What the walk reads of the grid. Passed by value and copied into locals:
/// after a store into the bitmap the compiler must assume any memory
/// changed, so members read through a pointer would be reloaded every step.
struct RayGrid {
  int lx, ly, lz;       ///< box lower corner, global voxel index
  unsigned nx, ny, nz;  ///< box size, voxels
  int mx, my, mz;       ///< ring masks
  int brick_bits_x, brick_bits_y;  ///< log2 of the bricks along x and y (LocalGrid::slot)
  const uint32_t* tabx;
  const uint32_t* taby;
  const uint32_t* tabz;
  /// Bit (s & 31) of word s >> 5: slot s was retained or passed in this scan.
  uint32_t* visited;
};

/// One ray's DDA state at its first voxel (Amanatides & Woo's tMax / tDelta
/// per axis, plus the steps left per axis that make it end in the target).
struct RaySetup {
  int steps;
  int step[3];
  int rem[3];
  double t[3];
  double dt[3];
};

/// The ray from `from` (voxel units, inside voxel `o`) to the centre of voxel `k`.
/// Inline: the vector walks set up a ray whenever a lane's ray ends.
inline RaySetup setup_ray(const Vec3& from, const VoxelKey& o, const VoxelKey& k) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RaySetup r;
  r.steps = 0;
  for (int a = 0; a < 3; ++a) {
    const int diff = k[a] - o[a];
    r.rem[a] = std::abs(diff);
    r.steps += r.rem[a];
    r.step[a] = diff > 0 ? 1 : -1;
    const double ad = std::max(std::abs(k[a] + 0.5 - from[a]), 1e-12);
    r.t[a] = diff == 0 ? kInf : (diff > 0 ? (o[a] + 1.0 - from[a]) : (from[a] - o[a])) / ad;
    r.dt[a] = 1.0 / ad;
  }
  return r;
}

/// Walks one ray until it reaches `k` (excluded) or leaves the box, appending
/// to `out` the slots it is the first in this scan to pass. Returns the new end of `out`.
uint32_t* trace_ray(const RayGrid& g, const VoxelKey& o, const RaySetup& ray, uint32_t* out, size_t* visits);

// The AVX-512 walks exist on x86 only; elsewhere (the ARM vehicle computer)
// the *_avx512 functions below are the portable walk and never chosen.
// KESTREL_NO_AVX512 builds the portable variant on x86 too (to check it).
#if (defined(__x86_64__) || defined(__i386__)) && !defined(KESTREL_NO_AVX512)
#define KESTREL_VOXEL_WINDOW_AVX512 1
#else
#define KESTREL_VOXEL_WINDOW_AVX512 0
#endif

/// Whether VoxelWindowMap uses its AVX-512 code (trace_rays_avx512,
/// trace_inner_rays_avx512, bin8_avx512 of point_binning.hpp): the CPU has
/// AVX-512 and set_vector_paths() did not turn it off.
bool avx512_available();
/// Turns the AVX-512 paths off (false) or back on, process-wide: for tests
/// of the portable paths, which a CPU with AVX-512 would otherwise never take.
void set_vector_paths(bool enabled);
/// The same walk for up to 8 rays at once, one per AVX-512 lane. Visits the
/// same voxels as trace_ray on each; only the order of `out` differs.
uint32_t* trace_rays_avx512(const RayGrid& g, const VoxelKey& o, const RaySetup* rays, int count, uint32_t* out,
                            size_t* visits);
/// The walks of all rays from `from` (voxel units, inside voxel `o`) to the
/// centres of `targets`, which must lie inside the box (cheaper: such a walk
/// cannot leave it). Appends to `out`, from index `used` on, the same voxels
/// trace_ray reports over the targets, each once, in another order; grows
/// `out` as needed. Returns the new number of used entries.
size_t trace_inner_rays_avx512(const RayGrid& g, const Vec3& from, const VoxelKey& o, const VoxelKey* targets,
                               size_t count, std::vector<uint32_t>& out, size_t used, size_t* visits);

}  // namespace mapping
}  // namespace kestrel
