// The local planner interface (after Nav2's Controller and TEB's PlannerInterface): given the
// local costmap as a distance field, the robot's pose, a target on the global path and the path
// itself, it computes the velocity command of one control cycle. ElasticBand and Dwa implement it;
// another local planner is another implementation, and the episode loop does not change.
#pragma once

#include <vector>

#include "core/geometry.h"
#include "core/grid2d.h"

namespace imaginav::planning {

struct VelocityCommand {
  double v = 0.0, w = 0.0;  // [m/s], [rad/s]
  bool feasible = false;    // false: the planner found no safe motion this cycle
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  // The local costmap: the distance [m] from each cell to the nearest obstacle.
  virtual void SetCostmap(const GridF& distance) = 0;
  // The graded cost of the local window in [0, 1] (the costmap's graded layers, cost / 252), on
  // the distance field's geometry, before each Compute when the costmap has graded layers; a
  // planner that does not weigh graded cost ignores it.
  virtual void SetGradedCost(const GridF& /*cost*/) {}
  virtual VelocityCommand Compute(const Pose2& pose, const Pose2& target,
                                  const std::vector<Point2>& path) = 0;
  // The robot's current velocities [m/s], [rad/s] from odometry, before each Compute; a planner
  // that plans from its own last command ignores them.
  virtual void SetVelocity(double /*v*/, double /*w*/) {}
  // Forgets any warm start (a new goal, a recovery).
  virtual void Reset() = 0;
  // The motion the last Compute chose, as robot poses ahead (for recorders; may be empty).
  virtual std::vector<Pose2> LocalPlan() const { return {}; }
};

}  // namespace imaginav::planning
