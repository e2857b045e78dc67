#pragma once
// Returns with no surface around them (issue 23, item 7): smoke, dust, rain
// and snow scatter single beams at random depths, so such a return has no
// neighbour at its own range, while a surface's return has several. This
// is the Dynamic Radius Outlier Removal of Charron, Phillips and Waslander
// ("De-noising of Lidar Point Clouds Corrupted by Snowfall", CRV 2018): a
// point is an outlier with fewer than `min_neighbours` returns within
//   r = max(min_radius, radius_factor * range * alpha),
// alpha the sweep's azimuth step, so the radius grows with the spacing of
// the beams. The neighbours are looked for on the range image (a window of
// +-2 columns and +-2 rings) instead of a k-d tree: a surface's neighbours
// within r are there by construction.
//
// What it costs: a surface seen at a grazing angle has its neighbours spread
// far apart along the beams (the footprint smears its range), and a thin
// object seen edge-on has few. On the simulated OS0-128 with its artefacts,
// at DROR's own k_min 3 and beta 3, the filter takes 99 % of the returns of
// smoke as dense as the smoke hall's hot layer and 4 % of a room's returns,
// nearly all of them seen at over 70 deg of incidence, which nearer views
// of the same surface replace (tests/framework/scan_filters_sim_test.cpp).

#include <cstdint>
#include <vector>

#include "kestrel/types.hpp"

namespace kestrel {

struct IsolatedReturnFilter {
  int min_neighbours = 0;      ///< 0: off. DROR's k_min: 3
  double radius_factor = 3.0;  ///< DROR's beta_mult, in azimuth steps
  double min_radius = 0.05;    ///< m: DROR's r_min, the floor at close range
};

/// 1 for each of scan.points that is isolated and rough (sensor frame, the
/// sensor at the origin; ring and column as the sensor numbers them).
std::vector<uint8_t> isolated_returns(const Scan& scan, const IsolatedReturnFilter& f);

}  // namespace kestrel
