// A dynamic window approach local planner in the manner of ROS base_local_planner's DWA (Fox,
// Burgard and Thrun, "The dynamic window approach to collision avoidance", 1997), the local
// planner the original system ran. Each cycle:
//   window    the velocities reachable within one control period from the current ones:
//             v in [max(0, v0 - a_max T), min(v_max, v0 + a_max T)] (the robot cannot reverse),
//             w in [max(-w_max, w0 - alpha_max T), min(w_max, w0 + alpha_max T)], T = sim_period
//   sample    vx_samples x vth_samples velocity pairs spread evenly over the window, ends included
//   simulate  each pair driven at constant velocity for sim_time along its exact arc, in steps of
//             at most sim_granularity metres and 0.1 rad
//   score     a trajectory with a pose closer than robot_radius to an obstacle is rejected (where
//             the robot already stands that close by the cell-quantised distance field, only a
//             pose closer than the start rejects it, so that the robot can move away); the
//             others cost
//               0.5 path_distance_bias (d_path(end) + d_path(front))
//             + 0.5 goal_distance_bias (|end - target| + |front - target'|)
//             + occdist_scale * max over the poses of the inflated cost (0..252)
//             with d_path the distance to the nearest point of the global path inside the local
//             costmap, `end` the trajectory's last pose, `front` the point
//             forward_point_distance ahead of it and target' the target moved as far again,
//             away from the robot (base_local_planner's path, alignment, goal and goal-front
//             terms; the alignment term d_path(front) is dropped within forward_point_distance
//             of the target); the inflated cost is the costmap's 252 exp(-k (d - r)).
// The cheapest trajectory's velocities are the command. Standing still is no candidate (as
// base_local_planner skips velocities below its minimum), and a pose outside the local costmap
// rejects a trajectory: with none left the cycle is infeasible, and the supervisor recovers.
// Deviation from base_local_planner: d_path and d_goal are straight-line distances, not its
// wavefront distances around obstacles, and there is no oscillation suppression (the episode's
// supervisor handles a robot that does not progress).
#pragma once

#include <vector>

#include "core/grid2d.h"
#include "core/options.h"
#include "core/robot.h"
#include "planning/local_planner.h"

namespace imaginav::planning {

struct DwaOptions {
  double sim_time = 1.7;                  // [s], (0, 10]
  double sim_granularity = 0.025;         // [m], (0, 1]
  int vx_samples = 6;                     // [1, 100]
  int vth_samples = 20;                   // [1, 200]
  double path_distance_bias = 32.0;       // >= 0
  double goal_distance_bias = 24.0;       // >= 0
  double occdist_scale = 0.02;            // >= 0; TurtleBot3 Burger's DWA value, chosen on maps/dev
  double forward_point_distance = 0.325;  // [m], [0, 5]
  // The robot's limits, footprint and control period and the costmap's inflation (an episode
  // sets them from its robot, its control rate and its costmap options).
  double v_max = RobotDescription{}.v_max;          // [m/s], > 0
  double w_max = RobotDescription{}.w_max;          // [rad/s], > 0
  double a_max = RobotDescription{}.a_max;          // [m/s^2], > 0
  double alpha_max = RobotDescription{}.alpha_max;  // [rad/s^2], > 0
  double robot_radius = RobotDescription{}.radius;  // [m], > 0
  double sim_period = 0.1;                          // [s], > 0
  double inflation_radius = 0.35;                   // [m], >= robot_radius
  double cost_scaling = 8.0;                        // [1/m], > 0
  void Declare(OptionTable& t);
  void Validate() const;
  // Takes the robot's limits and radius.
  void ApplyRobot(const RobotDescription& robot);
};

// One simulated trajectory and its score (for tests and figures).
struct DwaTrajectory {
  double v = 0.0, w = 0.0;
  std::vector<Pose2> poses;
  bool valid = false;
  double cost = 0.0;
};

class Dwa : public LocalPlanner {
 public:
  explicit Dwa(DwaOptions options = {});
  const DwaOptions& options() const { return options_; }

  void SetCostmap(const GridF& distance) override { distance_ = distance; }
  void SetVelocity(double v, double w) override { v0_ = v, w0_ = w; }
  VelocityCommand Compute(const Pose2& pose, const Pose2& target,
                          const std::vector<Point2>& path) override;
  void Reset() override { v0_ = w0_ = 0.0; }
  std::vector<Pose2> LocalPlan() const override {
    return chosen_ < 0 ? std::vector<Pose2>() : trajectories_[static_cast<size_t>(chosen_)].poses;
  }

  // Every sampled trajectory of the last Compute, in sampling order.
  const std::vector<DwaTrajectory>& trajectories() const { return trajectories_; }

 private:
  double Distance(const Point2& p) const;
  // What every trajectory of one cycle is scored against, computed once per cycle.
  struct Cycle {
    double start = 0.0;           // the field's distance at the robot
    Point2 target, front_target;  // the target, and the nose's target beyond it
    bool align = false;           // the alignment term applies (far enough from the target)
    std::vector<Point2> path;     // the global path's points inside the local costmap
  };
  Cycle MakeCycle(const Pose2& pose, const Pose2& target, const std::vector<Point2>& path) const;
  void Score(DwaTrajectory& t, const Cycle& c) const;
  DwaOptions options_;
  GridF distance_;
  double v0_ = 0.0, w0_ = 0.0;
  std::vector<DwaTrajectory> trajectories_;
  int chosen_ = -1;  // the index of the last Compute's chosen trajectory (-1: none)
};

}  // namespace imaginav::planning
