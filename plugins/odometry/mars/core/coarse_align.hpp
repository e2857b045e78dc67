#pragma once
// The convergence basin of MARS's registration: a coarse-to-fine rigid
// alignment of the newest sweep against the local surfel map, run before
// the spline rounds (registration.hpp).
//
// Why the rounds alone do not move far: each round associates a scan
// surfel only with a map surfel of the same level within one cell of it
// (0.25 m at the finest), weighs it with a Cauchy loss in units of the
// surfels' own spread (a few cm across a plane), and only re-associates a
// surfel once it moved by a fifth of its cell. A prediction off by
// decimetres thus leaves most fine surfels without a partner or with a
// weight near zero, and the coarse ones, few and down-weighted the same
// way, move the sweep by a fraction of the error per round; three rounds
// end far from the truth.
//
// Here instead, level by level from the coarsest, every surfel of that
// level is associated afresh at every step within a search radius that
// starts at `basin_radius` on the coarsest level and is one cell on the
// finer ones, and the residual's covariance is widened by half the level's
// cell (a graduated, level-scaled robust kernel): far surfels still pull
// while the error is large, and the finer levels take over as it shrinks,
// as in the MARS authors' coarse-to-fine registration. The step is a
// Gauss-Newton step of the rigid 6-DoF correction; directions the geometry
// does not constrain (information eigenvalue below degeneracy_ratio of the
// largest) are not moved, so a corridor or a forest cannot slide it.
#include "mars_config.hpp"
#include "registration.hpp"
#include "spline.hpp"
#include "surfel_map.hpp"

namespace kestrel::mars {

struct CoarseAlignment {
  /// The correction, to be applied on the left of the sweep's sensor poses in
  /// the map frame: x_map' = correction * x_map.
  Iso3 correction = Iso3::Identity();
  int steps = 0;         ///< Gauss-Newton steps over all levels
  bool full = false;     ///< every level ran (in flight: the quick look found the prediction suspect)
  int associations = 0;  ///< of the last step
  /// Sum of the last step's robust weights (on the finest level that ran):
  /// how much of the sweep fits the map, to compare alignments from several guesses.
  double fit = 0.0;
  double moved = 0.0;    ///< m, how far the correction moves the sweep's end pose
  double turned = 0.0;   ///< rad, how far it turns it
};

/// Aligns `scan` (its surfels placed on `spline` at their segments' times)
/// to `map`, on every level (`every_level`: a pair registration). In flight
/// (`every_level` false) the prediction is kept unless the coarsest level
/// finds it off by more than a tenth of its cell or a degree, and then the
/// alignment replaces it only if it fits the sweep 1.2 times better
/// (robust weights of the unwidened residuals on every level): where the
/// prediction was right both fit alike, as the finer levels undo the coarse
/// level's bias. A good prediction costs one level of a few steps. With
/// cfg.basin_steps 0 it returns the identity. Deterministic for any pool
/// size (sums in a fixed order).
CoarseAlignment coarse_align(const UniformSpline& spline, const WindowScan& scan, const LocalSurfelMap& map,
                             const MarsConfig& cfg, bool every_level, WorkerPool* pool = nullptr);

/// Applies a correction to the spline's control points with index >= first_free.
void apply_correction(UniformSpline* spline, long first_free, const Iso3& correction);

}  // namespace kestrel::mars
