#pragma once
// The first step of the paper's update (3.D), binning a scan's points into
// voxels, for eight points at once with AVX-512 (x86 only; the map uses it
// when avx512_available()). Per point the same arithmetic as
// VoxelWindowMap's scalar rule, so the same voxels: the squared range in
// double as (dx^2 + dy^2) + dz^2, then floor(p / resolution) per axis.
// Internal to the voxel_window core.
#include <cstdint>

#include "ray_tracer.hpp"

namespace kestrel {
namespace mapping {

#if KESTREL_VOXEL_WINDOW_AVX512

/// What binning needs to know of the scan and the box.
struct BinBox {
  double ox, oy, oz;   ///< sensor origin, m
  double r2max;        ///< squared maximum range, m^2
  double inv_res;      ///< 1 / voxel size
  int lx, ly, lz;      ///< box lower corner, global voxel index
  unsigned nx, ny, nz; ///< box size, voxels
  int mx, my, mz;      ///< ring masks
  int brick_bits_x, brick_bits_y;  ///< as in RayGrid
};

/// Points p[0..7]. Bit l of the result is set when point l lies within the
/// maximum range (so it is finite) and its voxel inside the box; for those
/// lanes key[a][l] is the voxel's key on axis a and slot[l] its slot. The
/// other lanes are for the scalar rule (beyond range, outside the box, or not finite).
unsigned bin8_avx512(const BinBox& box, const Vec3f* p, int32_t key[3][8], uint32_t slot[8]);

#endif

}  // namespace mapping
}  // namespace kestrel
