// The simulated robot: a differential drive with the limits of its RobotDescription (core/robot.h),
// integrated exactly along arcs at a fixed time step, and its contact with the world: a
// collision is the robot disk intersecting a leg or a wall; under-object is the disk
// intersecting an object top (both exact, against the map's shapes).
#pragma once

#include "core/geometry.h"
#include "core/robot.h"
#include "world/map.h"

namespace imaginav::sim {

// The pose after driving at constant (v, w) for dt: a straight line when w = 0, else the arc
// x' = x + v/w (sin(th + w dt) - sin th), y' = y - v/w (cos(th + w dt) - cos th), th' = th + w dt.
Pose2 IntegrateArc(const Pose2& p, double v, double w, double dt);

class DiffDrive {
 public:
  explicit DiffDrive(const Pose2& start, RobotDescription limits = {});
  // Moves the velocities toward the command within the acceleration limits, saturates them,
  // then integrates one step.
  void Step(double v_cmd, double w_cmd, double dt);
  const Pose2& pose() const { return pose_; }
  double v() const { return v_; }
  double w() const { return w_; }
  const RobotDescription& limits() const { return limits_; }

 private:
  RobotDescription limits_;
  Pose2 pose_;
  double v_ = 0.0, w_ = 0.0;
};

// Contacts of the robot disk of `radius` at p.
bool Collides(const world::Map& map, const Point2& p, double radius);
bool UnderObject(const world::Map& map, const Point2& p, double radius);

}  // namespace imaginav::sim
