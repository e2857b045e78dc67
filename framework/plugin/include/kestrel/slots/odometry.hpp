#pragma once
#include <optional>

#include "kestrel/plugin.hpp"

namespace kestrel {

/// Slot `odometry`: LiDAR odometry (paper 3.C). Estimates base_link relative
/// to its own start (identity at the first scan); the executive composes that
/// with Hardware::initial_pose() to place it in `map`.
class KESTREL_API Odometry : public Plugin {
 public:
  ~Odometry() override;
  /// Registers one sweep. Returns the pose at scan.end_time(), or nullopt
  /// while initialising. Throws std::invalid_argument for a scan with NaN
  /// point times, no points, or a stamp older than the previous scan's, and
  /// for NaN coordinates unless the plugin drops them as missing returns
  /// (a real sensor's organised cloud has them; `mars` drops and counts them).
  /// A sweep too sparse to register (a single point) is refused the same way,
  /// or gives nullopt, or an estimate flagged `degenerate`. Estimates are
  /// finite, and the same scene seen again gives no motion.
  virtual std::optional<OdometryEstimate> on_scan(const Scan& scan) = 0;
  /// Optional: the next sweep while it is being fired, so that a plugin can
  /// start on its first part (MARS builds the finished segments' surfels)
  /// instead of doing all of it once the sweep is complete. The one call
  /// not made on the odometry's worker: it comes on the flight loop's
  /// thread, from inside Hardware::advance(), usually before on_scan() of
  /// the previous sweep has even started, so it must return at once and be
  /// safe against the other calls. Reports may come for sweeps that never
  /// reach on_scan() (a LiDAR dropout, a rejected scan). A throw counts as
  /// an odometry error. on_scan() still gets the whole sweep, and its
  /// estimate must not depend on what was offered here, or whether
  /// anything was. Default: ignored.
  virtual void on_scan_progress(const ScanProgress& /*progress*/) {}
  /// IMU samples, for plugins that use them (initial gravity, motion prior).
  virtual void on_imu(const ImuSample& /*imu*/) {}
  /// Optional: the estimator's latest state in the odometry's own frame
  /// (base_link relative to the first scan, as the estimates), given on the
  /// odometry's worker just before on_scan() whenever the estimator has a
  /// valid one; offline tools give none. A loosely coupled odometry may take
  /// it as its estimate along directions its scans leave unconstrained (a
  /// tunnel's axis), where the estimator carries the pose on the IMU, and
  /// must then report no information there. Default: ignored.
  virtual void on_state(const VehicleState& /*state*/) {}
  /// Optional: the last scan's points moved to its end time, in base_link.
  /// `scan` is the one last given to on_scan(), again: a plugin may keep
  /// only the sweep's poses and deskew on request (in flight no one asks).
  /// Default: not supported (returns false).
  virtual bool deskewed_last_scan(const Scan& /*scan*/, std::vector<Vec3f>* /*points*/) const { return false; }
  /// Optional: registers `source` onto `target` as a problem of its own,
  /// outside the sequence that on_scan() builds (call it on a fresh
  /// instance: a plugin may reset its sequence state). `initial` is the
  /// guess of T_target_source: base_link at source.stamp in base_link at
  /// target.stamp, the target held still. Returns the refined
  /// T_target_source (covariance and degenerate flag as on_scan()'s), or
  /// nullopt if the plugin does not offer it: the offline tools then feed
  /// both scans to on_scan(), the source moved by the guess. With
  /// `source_in_target`, also the source's points in the target frame, each
  /// placed at its own time, index-aligned with source.points. Throws
  /// std::invalid_argument for bad scans, as on_scan().
  virtual std::optional<OdometryEstimate> register_scans(const Scan& /*target*/, const Scan& /*source*/,
                                                         const Pose& /*initial*/,
                                                         std::vector<Vec3f>* /*source_in_target*/) {
    return std::nullopt;
  }
};

}  // namespace kestrel
