#include "sim/supervisor.h"

#include <algorithm>
#include <cmath>

#include "core/options.h"
#include "sim/robot.h"

namespace imaginav::sim {

void SupervisorOptions::Declare(OptionTable& t) {
  t.Number("progress_timeout", progress_timeout, "s", Range::Closed(1e-3, 86400.0),
           "give up without 0.1 m of progress for this long")
      .Number("stall_timeout", stall_timeout, "s", Range::Closed(1e-3, 86400.0),
              "avoid the gap ahead after no progress for this long")
      .Number("avoid_radius", avoid_radius, "m", Range::Closed(0.05, 2.0),
              "radius of a keep-out zone")
      .Integer("max_avoids", max_avoids, Range::Closed(0, 100), "keep-out zones per goal")
      .Number("safety_horizon", safety_horizon, "s", Range::Closed(0.0, 10.0),
              "command safety check horizon (0: the safety filter off)")
      .Number("safety_margin", safety_margin, "m", Range::Closed(0.0, 1.0), "command safety margin")
      .Enum("recovery_behaviours", recovery_behaviours, {"spin", "spin_backup_wait"},
            "recovery behaviours: spin (turn in place toward the target every time) or "
            "spin_backup_wait (spin, back up where the robot may reverse, wait, in turn)")
      .Number("backup_distance", backup_distance, "m", Range::Closed(0.0, 1.0),
              "back-up recovery: distance driven backwards at 0.05 m/s")
      .Number("wait_time", wait_time, "s", Range::Closed(0.0, 10.0), "wait recovery: time at rest")
      .Integer("max_recoveries", max_recoveries, Range::Closed(0, 1000),
               "recoveries per goal before the episode ends stuck (0: unbounded)")
      .Integer("max_episode_recoveries", max_episode_recoveries, Range::Closed(0, 10000),
               "recoveries per episode before it ends stuck (0: unbounded)");
}

void SupervisorOptions::Validate(const std::string& owner) const { ValidateDeclared(*this, owner); }

void ProgressMonitor::NewGoal() {
  best_ = HUGE_VAL;
  keepouts_goal_ = 0;
}

ProgressMonitor::Verdict ProgressMonitor::Check(double t, double goal_distance, bool have_plan) {
  if (goal_distance < best_ - 0.1) {
    best_ = goal_distance;
    progress_at_ = t;
    return Verdict::kProgress;
  }
  if (t - progress_at_ > o_.stall_timeout && keepouts_goal_ < o_.max_avoids && have_plan) {
    ++keepouts_goal_;
    ++keepouts_;
    progress_at_ = t;
    return Verdict::kKeepOut;
  }
  return t - progress_at_ > o_.progress_timeout ? Verdict::kStuck : Verdict::kWaiting;
}

void SafetyFilter::AddScan(const Point2& robot, const std::vector<Point2>& hits) {
  scans_.emplace_back();
  for (const Point2& h : hits)
    if ((h - robot).norm() < 1.0) scans_.back().push_back(h);
  if (scans_.size() > 10) scans_.pop_front();
  recent_.clear();
  for (const auto& s : scans_) recent_.insert(recent_.end(), s.begin(), s.end());
}

double SafetyFilter::Nearest(const Point2& p) const {
  double best = HUGE_VAL;
  for (const Point2& h : recent_) best = std::min(best, (h - p).squaredNorm());
  return std::sqrt(best);
}

bool SafetyFilter::Unsafe(const Pose2& pose, double v, double w) const {
  if (o_.safety_horizon <= 0.0 || recent_.empty()) return false;
  const double now_d = Nearest(pose.position());
  const double limit = robot_.radius + o_.safety_margin;
  Pose2 q = pose;
  const int steps = std::max(1, static_cast<int>(std::ceil(o_.safety_horizon / 0.05)));
  for (int k = 0; k < steps && now_d < limit + 0.5; ++k) {
    q = IntegrateArc(q, v, w, o_.safety_horizon / steps);
    const double d = Nearest(q.position());
    if (d < limit && d < now_d) return true;
  }
  return false;
}

const char* Recovery::Name(Behaviour b) {
  switch (b) {
    case Behaviour::kSpin:
      return "spin";
    case Behaviour::kBackUp:
      return "back_up";
    case Behaviour::kWait:
      return "wait";
  }
  return "?";
}

void Recovery::Start(Behaviour behaviour, int cycles) {
  behaviour_ = behaviour;
  left_ = std::max(1, cycles);
  ++count_;
}

planning::VelocityCommand Recovery::Command(const Pose2& pose, const Pose2& target, double w_max,
                                            double backup_speed) {
  if (behaviour_ == Behaviour::kSpin) return Turn(pose, target, w_max);
  if (left_ > 0) --left_;
  return {behaviour_ == Behaviour::kBackUp ? -backup_speed : 0.0, 0.0, true};
}

planning::VelocityCommand Recovery::Turn(const Pose2& pose, const Pose2& target, double w_max) {
  if (left_ > 0) --left_;
  const double err = NormalizeAngle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.theta);
  return {0.0, std::clamp(2.0 * err, -w_max, w_max), true};
}

Supervisor::Supervisor(const SupervisorOptions& options, const RobotDescription& robot,
                       double control_rate)
    : o_(options),
      robot_(robot),
      cycles_per_second_(static_cast<int>(control_rate)),
      progress_(options),
      safety_(options, robot),
      recovery_(static_cast<int>(control_rate)) {
  o_.Validate();
}

std::string Supervisor::Exhausted() const { return exhausted_; }

namespace {
constexpr double kBackupSpeed = 0.05;  // [m/s]
}

void Supervisor::StartRecovery(Supervision& s, const char* cause) {
  using B = Recovery::Behaviour;
  // The budget: one more recovery than a limit allows is not begun; the goal is given up.
  auto spent = [&](int done, int limit, const char* where, const char* option) {
    if (limit <= 0 || done < limit) return false;
    exhausted_ = "needed a recovery (" + std::string(cause) + ") after " + std::to_string(done) +
                 where + " (" + option + " " + std::to_string(limit) + ")";
    return true;
  };
  if (spent(goal_recoveries_, o_.max_recoveries, " toward this goal", "max_recoveries") ||
      spent(recovery_.count(), o_.max_episode_recoveries, " in the episode",
            "max_episode_recoveries"))
    return;
  B next = B::kSpin;
  if (o_.recovery_behaviours == RecoveryBehaviours::kSpinBackupWait) {
    // Spin, back up, wait in turn; a robot that cannot reverse waits instead of backing up.
    const int k = recovery_.count() % 3;
    next = k == 0 ? B::kSpin : (k == 1 && robot_.allow_reverse ? B::kBackUp : B::kWait);
  }
  int cycles = cycles_per_second_;
  if (next == B::kBackUp)
    cycles = static_cast<int>(std::ceil(o_.backup_distance / kBackupSpeed * cycles_per_second_));
  if (next == B::kWait) cycles = static_cast<int>(std::ceil(o_.wait_time * cycles_per_second_));
  recovery_.Start(next, cycles);
  ++goal_recoveries_;
  s.replan = true;
  s.cause = cause;
}

Supervisor::Supervision Supervisor::Supervise(const Pose2& pose, const Pose2& target,
                                              const planning::VelocityCommand& local) {
  Supervision s;
  planning::VelocityCommand& out = s.command;
  const bool usable = local.feasible && (local.v >= 0.0 || robot_.allow_reverse);
  if (usable && !recovery_.active()) {
    out = local;
  } else {
    if (!recovery_.active()) StartRecovery(s, local.feasible ? "reverse" : "infeasible");
    if (!exhausted_.empty()) return s;  // a zero command; the episode ends
    out = recovery_.Command(pose, target, robot_.w_max, kBackupSpeed);
    if (out.v < 0.0 && safety_.Unsafe(pose, out.v, out.w)) out.v = 0.0;
  }
  out.feasible = true;
  // Turning in place cannot collide; only forward motion is filtered.
  if (out.v > 0.0 && o_.safety_horizon > 0.0 && !safety_.recent().empty()) {
    if (safety_.Unsafe(pose, out.v, out.w)) {
      out.v = 0.0;
      ++safety_stops_;
    }
    if (out.v == 0.0 && ++stalled_ >= cycles_per_second_ && !recovery_.active()) {
      StartRecovery(s, "held");
      stalled_ = 0;
    }
    if (out.v > 0.0) stalled_ = 0;
  }
  return s;
}

}  // namespace imaginav::sim
