// The supervisor of an episode (after Nav2's ProgressChecker and recovery behaviours): what
// watches and overrides the planners. Three parts, each usable and tested on its own:
//   ProgressMonitor  progress toward the goal: after `stall_timeout` without getting 0.1 m
//                    closer it asks for a keep-out zone on the path ahead (at most `max_avoids`
//                    per goal), after `progress_timeout` the episode ends as `stuck`
//   SafetyFilter     a command is cut to rotation when driving it for `safety_horizon` would
//                    bring the robot disk closer than `safety_margin` to a return of the last 10
//                    scans (exact points within 1 m; the laser is blind inside range_min), and
//                    closer than it is now
//   Recovery         a bounded recovery behaviour (after Nav2's): spin (one second of turning
//                    in place toward the target), back up (`backup_distance` at 0.05 m/s,
//                    only for a robot that may reverse, stopped by the safety filter) or wait
//                    (`wait_time` at rest). `recovery_behaviours: spin` spins every time;
//                    `spin_backup_wait` takes the three in turn, as Nav2's recovery tree does
// Supervisor combines them on the local planner's command. Every intervention is counted. With
// `max_recoveries` > 0 a goal that needs more recoveries than that is given up (`stuck`), and
// `max_episode_recoveries` > 0 bounds the episode's recoveries the same way.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/robot.h"
#include "planning/local_planner.h"

namespace imaginav::sim {

// recovery_behaviours: spin every time, or spin, back up, wait in turn.
enum class RecoveryBehaviours { kSpin, kSpinBackupWait };

struct SupervisorOptions {
  double progress_timeout = 60.0;  // ends as `stuck` without 0.1 m of progress for this [s], > 0
  double stall_timeout = 15.0;     // a keep-out zone after no progress for this [s], > 0
  double avoid_radius = 0.3;       // keep-out disk radius [m], [0.05, 2]
  int max_avoids = 4;              // keep-out zones per goal, [0, 100]
  double safety_horizon = 0.2;     // [s], [0, 10]; 0 turns the safety filter off
  double safety_margin = 0.01;     // [m], [0, 1]
  // spin: the supervisor before the bounded recovery
  RecoveryBehaviours recovery_behaviours = RecoveryBehaviours::kSpinBackupWait;
  double backup_distance = 0.10;    // [m], [0, 1]
  double wait_time = 1.0;           // [s], [0, 10]
  int max_recoveries = 8;           // per goal, [0, 1000]; 0: unbounded
  int max_episode_recoveries = 20;  // per episode, [0, 10000]; 0: unbounded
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
  enum class Behaviour { kSpin, kBackUp, kWait };
  static const char* Name(Behaviour b);  // spin, back_up, wait
  explicit Recovery(int cycles) : cycles_(cycles) {}
  bool active() const { return left_ > 0; }
  // A spin of the recovery's cycles.
  void Start() { Start(Behaviour::kSpin, cycles_); }
  // `behaviour` for `cycles` control cycles (at least one).
  void Start(Behaviour behaviour, int cycles);
  Behaviour behaviour() const { return behaviour_; }
  // One cycle of turning in place toward `target`, at most `w_max`.
  planning::VelocityCommand Turn(const Pose2& pose, const Pose2& target, double w_max);
  // One cycle of the running behaviour: Turn, backing up at `backup_speed` [m/s], or rest.
  planning::VelocityCommand Command(const Pose2& pose, const Pose2& target, double w_max,
                                    double backup_speed);
  int count() const { return count_; }

 private:
  int cycles_, left_ = 0, count_ = 0;
  Behaviour behaviour_ = Behaviour::kSpin;
};

class Supervisor {
 public:
  // The command to drive (feasible set) and whether a recovery began with it: then reset the
  // local planner and plan again.
  struct Supervision {
    planning::VelocityCommand command;
    bool replan = false;
    const char* cause = nullptr;  // why a recovery began: infeasible, reverse or held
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
  // A new goal: the progress monitor's and the recovery budget's.
  void NewGoal() {
    progress_.NewGoal();
    goal_recoveries_ = 0;
  }
  // Why the recovery budget is spent (empty while it is not): a recovery was needed beyond the
  // goal's or the episode's limit, and none was begun.
  std::string Exhausted() const;
  // The behaviour the last recovery ran.
  Recovery::Behaviour behaviour() const { return recovery_.behaviour(); }

 private:
  void StartRecovery(Supervision& s, const char* cause);
  SupervisorOptions o_;
  RobotDescription robot_;
  int cycles_per_second_;
  ProgressMonitor progress_;
  SafetyFilter safety_;
  Recovery recovery_;
  int stalled_ = 0, safety_stops_ = 0, goal_recoveries_ = 0;
  std::string exhausted_;
};

}  // namespace imaginav::sim
