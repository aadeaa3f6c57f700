// The supervisor of an episode (after Nav2's ProgressChecker and recovery behaviours): what
// watches and overrides the planners. Three parts, each usable and tested on its own:
//   ProgressMonitor  progress toward the goal: after `stall_timeout` without getting 0.1 m
//                    closer it asks for a keep-out zone on the path ahead (at most `max_avoids`
//                    per goal), after `progress_timeout` the episode ends as `stuck`
//   SafetyFilter     a command is cut to rotation when driving it for `safety_horizon` would
//                    bring the robot disk closer than `safety_margin` to a return of the last 10
//                    scans (exact points within 1 m; the laser is blind inside range_min), and
//                    closer than it is now
//   Recovery         one second of turning in place toward the target (no creeping on)
// Supervisor combines them on the local planner's command. Every intervention is counted.
#pragma once

#include <deque>
#include <vector>

#include "core/geometry.h"
#include "core/robot.h"
#include "planning/local_planner.h"

namespace imaginav::sim {

struct SupervisorOptions {
  double progress_timeout = 60.0;  // ends as `stuck` without 0.1 m of progress for this [s], > 0
  double stall_timeout = 15.0;     // a keep-out zone after no progress for this [s], > 0
  double avoid_radius = 0.3;       // keep-out disk radius [m], [0.05, 2]
  int max_avoids = 4;              // keep-out zones per goal, [0, 100]
  double safety_horizon = 0.2;     // [s], [0, 10]; 0 turns the safety filter off
  double safety_margin = 0.01;     // [m], [0, 1]
  void Declare(OptionTable& t);
  void Validate(const std::string& owner = "supervisor options") const;
};

class ProgressMonitor {
 public:
  enum class Verdict { kProgress, kWaiting, kKeepOut, kStuck };
  explicit ProgressMonitor(const SupervisorOptions& options) : o_(options) {}
  // A new goal: progress is measured afresh and the keep-out budget refills.
  void NewGoal();
  // At time t [s], `goal_distance` [m] from the goal; keep-outs only when there is a plan.
  Verdict Check(double t, double goal_distance, bool have_plan);
  int keepouts_this_goal() const { return keepouts_goal_; }
  int keepouts() const { return keepouts_; }

 private:
  SupervisorOptions o_;
  double best_ = HUGE_VAL, progress_at_ = 0.0;
  int keepouts_goal_ = 0, keepouts_ = 0;
};

class SafetyFilter {
 public:
  SafetyFilter(const SupervisorOptions& options, const RobotDescription& robot)
      : o_(options), robot_(robot) {}
  // The returns of one scan taken at `robot`; those within 1 m are kept for 10 scans.
  void AddScan(const Point2& robot, const std::vector<Point2>& hits);
  // Whether driving (v, w) from `pose` for the horizon brings the disk too close (see above).
  bool Unsafe(const Pose2& pose, double v, double w) const;
  const std::vector<Point2>& recent() const { return recent_; }

 private:
  double Nearest(const Point2& p) const;
  SupervisorOptions o_;
  RobotDescription robot_;
  std::deque<std::vector<Point2>> scans_;
  std::vector<Point2> recent_;  // the union of scans_
};

class Recovery {
 public:
  explicit Recovery(int cycles) : cycles_(cycles) {}
  bool active() const { return left_ > 0; }
  void Start();
  // One cycle of turning in place toward `target`, at most `w_max`.
  planning::VelocityCommand Turn(const Pose2& pose, const Pose2& target, double w_max);
  int count() const { return count_; }

 private:
  int cycles_, left_ = 0, count_ = 0;
};

class Supervisor {
 public:
  // The command to drive (feasible set) and whether a recovery began with it: then reset the
  // local planner and plan again.
  struct Supervision {
    planning::VelocityCommand command;
    bool replan = false;
  };
  Supervisor(const SupervisorOptions& options, const RobotDescription& robot, double control_rate);
  ProgressMonitor& progress() { return progress_; }
  const ProgressMonitor& progress() const { return progress_; }
  void AddScan(const Point2& robot, const std::vector<Point2>& hits) {
    safety_.AddScan(robot, hits);
  }
  // The command to drive, from the local planner's: a usable command passes (cut to rotation
  // when unsafe); an infeasible one, a reversing one for a robot that cannot reverse, or a robot
  // held by the safety filter for a second starts a recovery.
  Supervision Supervise(const Pose2& pose, const Pose2& target,
                        const planning::VelocityCommand& local);
  int recoveries() const { return recovery_.count(); }
  int safety_stops() const { return safety_stops_; }

 private:
  SupervisorOptions o_;
  RobotDescription robot_;
  int cycles_per_second_;
  ProgressMonitor progress_;
  SafetyFilter safety_;
  Recovery recovery_;
  int stalled_ = 0, safety_stops_ = 0;
};

}  // namespace imaginav::sim
