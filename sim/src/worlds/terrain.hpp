#pragma once
// Rough ground as a height field (internal to libkestrel_sim): a grid of
// heights, triangulated for the ray caster, with the surface's exact height
// at any point for placing things on it.
#include <vector>

#include "generator_util.hpp"
#include "mesh_builder.hpp"

namespace kestrel::sim::gen {

struct HeightField {
  double x0 = 0, y0 = 0, cell = 0.5;  ///< the grid's corner and spacing, m
  int nx = 2, ny = 2;                 ///< vertices along x and y
  std::vector<double> z;              ///< heights, z[ix + nx * iy]

  HeightField(double x_min, double y_min, double x_max, double y_max, double cell_size);
  double& at_vertex(int ix, int iy) { return z[size_t(ix) + size_t(nx) * size_t(iy)]; }
  double at_vertex(int ix, int iy) const { return z[size_t(ix) + size_t(nx) * size_t(iy)]; }
  /// The height of the triangulated surface at (x, y), clamped to the grid.
  double height(double x, double y) const;
  double min_height() const;
  /// Two triangles a cell, split as height() assumes.
  void add_to(MeshBuilder* mesh) const;
};

/// Undulating ground: a sum of random plane waves, wavelengths 4-25 m, whose
/// 1-sigma height is `amplitude`, plus per-vertex roughness of `roughness`.
void add_waves(HeightField* h, Rng& rng, double amplitude, double roughness);
/// A heap of debris or a hillock: a Gaussian bump of peak `height` and 1-sigma radius `radius`.
void add_mound(HeightField* h, double x, double y, double radius, double height);
/// Levels the ground to its height at (x, y) within `radius`, blending out over
/// as much again: take-off and landing pads.
void flatten(HeightField* h, double x, double y, double radius);

}  // namespace kestrel::sim::gen
