#include "sim/robot.h"

#include <algorithm>
#include <cmath>

#include "core/options.h"

namespace imaginav::sim {

Pose2 IntegrateArc(const Pose2& p, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) {
    return {p.x + v * dt * std::cos(p.theta), p.y + v * dt * std::sin(p.theta), p.theta};
  }
  const double th = p.theta + w * dt;
  return {p.x + v / w * (std::sin(th) - std::sin(p.theta)),
          p.y - v / w * (std::cos(th) - std::cos(p.theta)), NormalizeAngle(th)};
}

DiffDrive::DiffDrive(const Pose2& start, RobotDescription limits) : limits_(limits), pose_(start) {
  limits_.Validate();
}

void DiffDrive::Step(double v_cmd, double w_cmd, double dt) {
  const double v_lo = limits_.allow_reverse ? -limits_.v_max : 0.0;
  v_cmd = std::clamp(v_cmd, v_lo, limits_.v_max);
  w_cmd = std::clamp(w_cmd, -limits_.w_max, limits_.w_max);
  v_ += std::clamp(v_cmd - v_, -limits_.a_max * dt, limits_.a_max * dt);
  w_ += std::clamp(w_cmd - w_, -limits_.alpha_max * dt, limits_.alpha_max * dt);
  pose_ = IntegrateArc(pose_, v_, w_, dt);
}

bool Collides(const world::Map& map, const Point2& p, double radius) {
  return map.ObstacleDistance(p) < radius;
}

bool UnderObject(const world::Map& map, const Point2& p, double radius) {
  return map.TopDistance(p) < radius;
}

}  // namespace imaginav::sim
