#pragma once
// Fault injection (`faults:` in a pipeline, docs/faults.md): each fault wraps
// the slot it breaks in a decorator that behaves like the plugin except inside
// the fault's time window. The flight loop and the plugins do not know; the
// supervisor has to notice, which is the point of the exercise.
#include <functional>

#include "pipeline.hpp"

namespace kestrel {

/// Wraps the pipeline's slots for every fault in cfg.faults. `clock` is the
/// simulated time. Called after the plugins are built and before they are
/// configured, so that configure/activate reach the real plugin through the wrapper.
void inject_faults(const PipelineConfig& cfg, const std::function<double()>& clock, Pipeline& p);

}  // namespace kestrel
