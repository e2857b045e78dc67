#include "mission_runner.hpp"

#include <cmath>

namespace kestrel {
namespace {
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
constexpr double kSettleSpeed = 0.15;  // m/s: slower than this counts as arrived
constexpr double kSettleTime = 0.5;    // s the vehicle must stay settled
}  // namespace

MissionRunner::MissionRunner(const MissionConfig& cfg, const Pose& start)
    : tasks_(cfg.tasks), start_(start), hold_p_(start.position) {
  VehicleState s;
  s.orientation = start.orientation;
  hold_yaw_ = s.yaw();
}

std::string MissionRunner::phase() const {
  if (failed_) return "failed";
  if (index_ >= tasks_.size()) return "done";
  return tasks_[index_].type + " " + std::to_string(index_ + 1) + "/" + std::to_string(tasks_.size());
}

void MissionRunner::insert_goal(const Vec3& goal, double yaw) {
  MissionTask t;
  t.type = "goto";
  t.params = Params::defaults(*task_schema("goto"));
  t.params.set("position", std::vector<double>{goal.x(), goal.y(), goal.z()});
  t.params.set("yaw", yaw);
  insert_now(t, "superseded by operator goal");
}

void MissionRunner::insert_now(const MissionTask& t, const std::string& why) {
  tasks_.insert(tasks_.begin() + static_cast<long>(std::min(index_ + (started_ ? 1 : 0), tasks_.size())), t);
  if (started_ && index_ < tasks_.size()) {
    // Abandon the current task in favour of the operator's.
    results_.push_back({{"type", tasks_[index_].type}, {"ok", false}, {"reason", why}});
    ++index_;
    started_ = false;
  }
}

// --- operator console (issue 9) ---
void MissionRunner::insert_hold(const Vec3& p, double yaw) {
  MissionTask t;
  t.type = "hover";
  t.params = Params::defaults(*task_schema("hover"));
  t.params.set("duration", 1e4);  // until the operator says otherwise (the schema's maximum)
  insert_now(t, "superseded by operator hold");
  hold_p_ = p;
  hold_yaw_ = std::isnan(yaw) ? hold_yaw_ : yaw;
}

void MissionRunner::land_now() {
  if (index_ >= tasks_.size()) return;
  if (started_) results_.push_back({{"type", tasks_[index_].type}, {"ok", false}, {"reason", "superseded by operator land"}});
  MissionTask t;
  t.type = "land";
  t.params = Params::defaults(*task_schema("land"));
  tasks_.resize(index_);
  tasks_.push_back(t);
  started_ = false;
}
// --- end operator console ---

void MissionRunner::start_task(double t, const VehicleState& est) {
  started_ = true;
  task_t0_ = t;
  settled_since_ = -1;
  moved_goal_.reset();
  moved_why_.clear();
  const MissionTask& task = tasks_[index_];
  if (task.type == "takeoff") {
    hold_p_ = Vec3(est.position.x(), est.position.y(), start_.position.z() + task.params.get_double("altitude"));
    hold_yaw_ = est.yaw();
  } else if (task.type == "rotate") {
    hold_yaw_ = est.yaw();
  }
}

std::optional<MissionRunner::Relaxable> MissionRunner::relaxable_goal() const {
  if (finished() || tasks_[index_].type != "goto") return std::nullopt;
  const Params& p = tasks_[index_].params;
  if (p.get_bool("direct") || !(p.get_double("relax") > 0)) return std::nullopt;
  const auto& g = p.get_vector("position");
  return Relaxable{index_, Vec3(g[0], g[1], g[2]), p.get_double("relax"), moved_goal_};
}

void MissionRunner::move_goal(const Vec3& to, const std::string& why) {
  const std::optional<Relaxable> r = relaxable_goal();
  if (!r) return;
  if ((to - r->requested).norm() < 1e-9) {  // back to the goal asked for
    moved_goal_.reset();
    moved_why_.clear();
    return;
  }
  moved_goal_ = to;
  moved_why_ = why;
}

void MissionRunner::note_move(const Vec3& requested) {
  if (!moved_goal_) return;
  Json& r = results_.back();
  r["moved_to"] = {moved_goal_->x(), moved_goal_->y(), moved_goal_->z()};
  r["moved_m"] = (*moved_goal_ - requested).norm();
  r["moved_because"] = moved_why_;
}

void MissionRunner::finish_task(double t, bool ok, const std::string& why) {
  results_.push_back({{"type", tasks_[index_].type}, {"ok", ok}, {"t_start", task_t0_}, {"t_end", t},
                      {"reason", why}});
  if (!ok) {
    failed_ = true;
    failure_ = tasks_[index_].type + " " + std::to_string(index_ + 1) + ": " + why;
  }
  ++index_;
  started_ = false;
}

MissionIntent MissionRunner::update(double t, const VehicleState& est, const TrackingOutput& track, bool landed) {
  MissionIntent in;
  if (failed_) {
    in.kind = MissionIntent::Failed;
    return in;
  }
  if (index_ >= tasks_.size()) {
    in.kind = MissionIntent::Done;
    return in;
  }
  const bool fresh = !started_;
  if (fresh) start_task(t, est);
  const MissionTask& task = tasks_[index_];
  const Params& p = task.params;
  const double elapsed = t - task_t0_;
  const bool slow = est.velocity.norm() < kSettleSpeed;
  auto settled = [&](bool cond, double need = kSettleTime) {
    if (!cond) {
      settled_since_ = -1;
      return false;
    }
    if (settled_since_ < 0) settled_since_ = t;
    return t - settled_since_ >= need;
  };
  auto timed_out = [&]() { return p.has("timeout") && elapsed > p.get_double("timeout"); };

  in.kind = MissionIntent::HoldAt;
  in.waypoint = {t, hold_p_, hold_yaw_};
  if (task.type == "takeoff") {
    if (settled((est.position - hold_p_).norm() < p.get_double("tolerance") && slow)) finish_task(t, true, "reached");
    else if (timed_out()) finish_task(t, false, "timeout before reaching take-off altitude");
  } else if (task.type == "goto") {
    const auto& g = p.get_vector("position");
    const Vec3 requested(g[0], g[1], g[2]);
    const Vec3 goal = moved_goal_.value_or(requested);
    const double yaw = std::isnan(p.get_double("yaw")) ? hold_yaw_ : p.get_double("yaw");
    const bool direct = p.get_bool("direct");
    if (direct) {
      in.waypoint = {t, goal, yaw};
    } else {
      in.kind = MissionIntent::FollowPlan;
      in.goal = goal;
      in.yaw = yaw;
      in.new_goal = fresh;
    }
    const bool at_goal = (est.position - goal).norm() < p.get_double("tolerance") && slow &&
                         (direct || track.status == TrackingStatus::Finished);
    if (settled(at_goal, p.get_double("settle"))) {
      hold_p_ = goal;
      hold_yaw_ = yaw;
      finish_task(t, true, "reached");
      // The flight loop judges it by the truth, against the goal asked for.
      results_.back()["goal"] = {requested.x(), requested.y(), requested.z()};
      note_move(requested);
    } else if (timed_out()) {
      finish_task(t, false, "timeout before reaching the goal");
      note_move(requested);
    }
  } else if (task.type == "hover") {
    if (elapsed >= p.get_double("duration")) finish_task(t, true, "held");
  } else if (task.type == "rotate") {
    const double angle = p.get_double("angle"), rate = p.get_double("rate");
    const double turned = std::min(std::abs(angle), rate * elapsed);
    in.waypoint.yaw = wrap(hold_yaw_ + std::copysign(turned, angle));
    if (turned >= std::abs(angle) && std::abs(wrap(est.yaw() - in.waypoint.yaw)) < 0.05 && slow) {
      hold_yaw_ = in.waypoint.yaw;
      finish_task(t, true, "turned");
    } else if (timed_out()) {
      finish_task(t, false, "timeout before completing the turn");
    }
  } else if (task.type == "land") {
    in.kind = MissionIntent::Land;
    if (landed) finish_task(t, true, "landed");
    else if (timed_out()) finish_task(t, false, "timeout before touching down");
  }
  return in;
}

}  // namespace kestrel
