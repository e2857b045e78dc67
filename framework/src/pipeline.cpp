#include "pipeline.hpp"

#include "fault_injection.hpp"
#include "lidar_composite.hpp"

#include <iostream>

namespace kestrel {

namespace {
template <class T>
std::shared_ptr<T> make(const PipelineConfig& cfg, const PluginRegistry& reg, const std::string& slot) {
  const SlotConfig& sc = cfg.slots.at(slot);
  try {
    return reg.create<T>(slot, sc.plugin);
  } catch (const std::exception& e) {
    throw BringUpError("cannot build " + slot + " plugin '" + sc.plugin + "': " + e.what());
  }
}
}  // namespace

void Pipeline::deactivate_all() {
  for (const auto& slot : slot_names()) {
    auto it = by_slot.find(slot);
    if (it == by_slot.end() || !it->second) continue;
    try {
      it->second->deactivate();
    } catch (const std::exception& e) {
      std::cerr << "[warn] " << slot << ": deactivate threw: " << e.what() << "\n";
    }
  }
}

Pipeline build_pipeline(const PipelineConfig& cfg, const PluginRegistry& reg, const std::function<double()>& clock,
                        uint64_t seed, Recorder* rec) {
  Pipeline p;
  p.hardware = make<Hardware>(cfg, reg, "hardware");
  p.odometry = make<Odometry>(cfg, reg, "odometry");
  p.mapping = make<Mapping>(cfg, reg, "mapping");
  p.estimation = make<Estimation>(cfg, reg, "estimation");
  p.planner = make<Planner>(cfg, reg, "planning");
  p.tracker = make<Tracker>(cfg, reg, "tracking");
  p.controller = make<Controller>(cfg, reg, "control");
  p.by_slot = {{"hardware", p.hardware}, {"odometry", p.odometry}, {"mapping", p.mapping},
               {"estimation", p.estimation}, {"planning", p.planner}, {"tracking", p.tracker},
               {"control", p.controller}};
  inject_faults(cfg, clock, p);  // no-op without `faults:`

  // Each plugin gets its own seed stream, so adding randomness to one module
  // does not change another's.
  uint64_t k = 0;
  for (const auto& slot : slot_names()) {
    const SlotConfig& sc = cfg.slots.at(slot);
    p.contexts[slot] = std::make_unique<ExecContext>(slot + "/" + sc.plugin, clock, seed * 1000003ull + (++k), true,
                                                     cfg.dir, cfg.world, rec);
  }
  auto configure = [&](const std::string& slot) {
    const SlotConfig& sc = cfg.slots.at(slot);
    ExecContext& ctx = *p.contexts.at(slot);
    const PluginInfo& info = reg.find(slot, sc.plugin);
    if (info.flags & kNeedsGroundTruth) {
      const GroundTruthSource* gt = p.hardware->ground_truth();
      if (!gt)
        throw BringUpError(slot + " plugin '" + sc.plugin + "' needs the simulator's ground truth, but hardware plugin '" +
                           cfg.slots.at("hardware").plugin + "' has none");
      ctx.set_ground_truth(gt);
    }
    try {
      p.by_slot.at(slot)->configure(sc.params, ctx);
    } catch (const std::exception& e) {
      throw BringUpError("configure of " + slot + " plugin '" + sc.plugin + "' failed: " + e.what());
    } catch (...) {
      throw BringUpError("configure of " + slot + " plugin '" + sc.plugin + "' threw a non-standard exception");
    }
  };
  // The hardware first: it defines whether we are simulated and where the LiDAR sits.
  configure("hardware");
  if (cfg.lidar) {
    // The vehicle's LiDAR half (lidar_composite.hpp), configured like a slot of its own.
    std::shared_ptr<Hardware> lidar;
    try {
      lidar = reg.create<Hardware>("hardware", cfg.lidar->plugin);
    } catch (const std::exception& e) {
      throw BringUpError("cannot build lidar plugin '" + cfg.lidar->plugin + "': " + e.what());
    }
    auto ctx = std::make_unique<ExecContext>("lidar/" + cfg.lidar->plugin, clock, seed * 1000003ull, true, cfg.dir,
                                             cfg.world, rec);
    try {
      lidar->configure(cfg.lidar->params, *ctx);
    } catch (const std::exception& e) {
      throw BringUpError("configure of lidar plugin '" + cfg.lidar->plugin + "' failed: " + e.what());
    }
    p.contexts["lidar"] = std::move(ctx);
    p.hardware = std::make_shared<LidarComposite>(p.hardware, lidar);
    p.by_slot["hardware"] = p.hardware;
  }
  const bool simulated = p.hardware->ground_truth() != nullptr;
  const Iso3 extrinsic = p.hardware->lidar_extrinsic();
  for (auto& [slot, ctx] : p.contexts) {
    ctx->set_extrinsic(extrinsic);
    ctx->set_simulated(simulated);
    if (!simulated) ctx->set_ground_truth(nullptr);
  }
  for (const auto& slot : slot_names())
    if (slot != "hardware") configure(slot);
  for (const auto& slot : slot_names()) {
    try {
      p.by_slot.at(slot)->activate();
    } catch (const std::exception& e) {
      throw BringUpError("activate of " + slot + " plugin '" + cfg.slots.at(slot).plugin + "' failed: " + e.what());
    }
  }
  return p;
}

}  // namespace kestrel
