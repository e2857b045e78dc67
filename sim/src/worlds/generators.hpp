#pragma once
// One function a world kind (internal to libkestrel_sim); world_generator.cpp
// checks the parameters, seeds the draws and dispatches.
#include "generator_util.hpp"
#include "kestrel/sim/world_generator.hpp"

namespace kestrel::sim::gen {

WorldSpec cluttered_hall(Rng& rng, const GeneratorParams& p);
WorldSpec pillar_forest(Rng& rng, const GeneratorParams& p);
WorldSpec rooms(Rng& rng, const GeneratorParams& p);
WorldSpec rubble(Rng& rng, const GeneratorParams& p);
WorldSpec forest_yard(Rng& rng, const GeneratorParams& p);
WorldSpec tunnel(Rng& rng, const GeneratorParams& p);
WorldSpec smoke_hall(Rng& rng, const GeneratorParams& p);

}  // namespace kestrel::sim::gen
