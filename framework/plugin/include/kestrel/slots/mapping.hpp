#pragma once
#include "kestrel/obstacle_map.hpp"
#include "kestrel/plugin.hpp"

namespace kestrel {

/// Slot `mapping`: occupancy mapping of obstacles (paper 3.D).
class KESTREL_API Mapping : public Plugin {
 public:
  ~Mapping() override;
  /// Integrates one registered scan. Throws std::invalid_argument for a
  /// non-finite origin or an empty scan, leaving the map unchanged.
  virtual void insert(const RegisteredScan& scan) = 0;
  /// The current obstacles as an immutable, thread-safe snapshot: it never
  /// changes once taken, its stamp() is the newest inserted scan's, and it
  /// may be queried on several threads at once while insert() goes on (the
  /// flight loop calls insert() and obstacles() on one thread, planning
  /// queries on another). An obstacle that later scans see through (their
  /// rays end beyond it) leaves the map.
  virtual ObstacleMapPtr obstacles() const = 0;
  /// Occupied and free voxel counts (for reports and tools).
  virtual void counts(size_t* occupied, size_t* free) const { *occupied = obstacles()->centres().size(); *free = 0; }
  /// Writes the whole map in the plugin's own file format to `stem` plus that
  /// format's extension (OctoMap: ".bt", which octovis opens) and returns the
  /// path written; "" if the plugin has no such format. For offline tools
  /// (`kestrel map`), never called during a flight. Throws std::runtime_error
  /// naming the file if the write fails.
  virtual std::string write_native(const std::string& /*stem*/) const { return ""; }
};

}  // namespace kestrel
