#pragma once
// The ray walk of the paper's free-space update (3.D): the 3D DDA of dda.hpp
// written out for the local grid, in a scalar form and an AVX-512 form that
// walks eight rays at once. Both visit exactly the voxels dda_traverse
// visits (same arithmetic, same tie-breaking), stamp every voxel this scan
// has not touched yet and report it, with its previous stamp, for the
// history update that follows (VoxelWindowMap::count_misses). Internal to
// the voxel_window core.
#include <cstddef>
#include <cstdint>

#include "kestrel/mapping/local_grid.hpp"
#include "kestrel/types.hpp"

namespace kestrel {
namespace mapping {

/// What the walk reads of the grid. Passed by value and copied into locals:
/// after a byte store into the stamps the compiler must assume any memory
/// changed, so members read through a pointer would be reloaded every step.
struct RayGrid {
  int lx, ly, lz;       ///< box lower corner, global voxel index
  unsigned nx, ny, nz;  ///< box size, voxels
  int mx, my, mz;       ///< ring masks
  int brick_bits_x, brick_bits_y;  ///< log2 of the bricks along x and y (LocalGrid::slot)
  const uint32_t* tabx;
  const uint32_t* taby;
  const uint32_t* tabz;
  uint8_t* stamps;  ///< readable 3 bytes past the last slot (the vector walk loads 4 bytes)
  uint8_t now8;
};

/// Where the walk appends the voxels it is the first in this scan to pass.
struct FreshOut {
  uint32_t* slot;
  uint8_t* old_stamp;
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
RaySetup setup_ray(const Vec3& from, const VoxelKey& o, const VoxelKey& k);

/// Walks one ray until it reaches `k` (excluded) or leaves the box. Returns the new end of `out`.
FreshOut trace_ray(const RayGrid& g, const VoxelKey& o, const RaySetup& ray, FreshOut out, size_t* visits);

/// Whether this CPU runs trace_rays_avx512.
bool avx512_available();
/// The same walk for up to 8 rays at once, one per AVX-512 lane. Visits the
/// same voxels as trace_ray on each; only the order of `out` differs.
FreshOut trace_rays_avx512(const RayGrid& g, const VoxelKey& o, const RaySetup* rays, int count, FreshOut out,
                           size_t* visits);

}  // namespace mapping
}  // namespace kestrel
