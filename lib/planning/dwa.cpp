#include "planning/dwa.h"

#include <algorithm>
#include <cmath>

#include "core/options.h"

namespace imaginav::planning {

void DwaOptions::ApplyRobot(const RobotDescription& robot) {
  v_max = robot.v_max;
  w_max = robot.w_max;
  a_max = robot.a_max;
  alpha_max = robot.alpha_max;
  robot_radius = robot.radius;
}

void DwaOptions::Declare(OptionTable& t) {
  t.Number("sim_time", sim_time, "s", Range::Closed(1e-3, 10.0), "DWA: trajectory simulation time")
      .Number("sim_granularity", sim_granularity, "m", Range::Closed(1e-3, 1.0),
              "DWA: simulation step at most")
      .Integer("vx_samples", vx_samples, Range::Closed(1, 100), "DWA: linear velocity samples")
      .Integer("vth_samples", vth_samples, Range::Closed(1, 200), "DWA: angular velocity samples")
      .Number("path_distance_bias", path_distance_bias, "1/m", Range::Closed(0.0, 1e6),
              "DWA weight: distance to the global path")
      .Number("goal_distance_bias", goal_distance_bias, "1/m", Range::Closed(0.0, 1e6),
              "DWA weight: distance to the local goal")
      .Number("occdist_scale", occdist_scale, "", Range::Closed(0.0, 1e6),
              "DWA weight: inflated obstacle cost")
      .Number("forward_point_distance", forward_point_distance, "m", Range::Closed(0.0, 5.0),
              "DWA: the scored point ahead of a trajectory's end");
  DeclareRobotLimits(t, "DWA", v_max, w_max, a_max, alpha_max);
  t.Number("robot_radius", robot_radius, "m", Range::Positive(), "DWA footprint")
      .DerivedFrom("robot.radius")
      .Number("sim_period", sim_period, "s", Range::Positive(), "DWA control period")
      .DerivedFrom("control_rate")
      .Number("inflation_radius", inflation_radius, "m", Range::Closed(0.0, 100.0),
              "DWA obstacle cost inflation; >= robot_radius")
      .DerivedFrom("costmap.inflation_radius")
      .Number("cost_scaling", cost_scaling, "1/m", Range::Positive(), "DWA obstacle cost decay")
      .DerivedFrom("costmap.cost_scaling");
}

void DwaOptions::Validate() const {
  const std::string o = "dwa options";
  ValidateDeclared(*this, o);
  RequireRange(o, "inflation_radius", inflation_radius, robot_radius, 100.0);
}

Dwa::Dwa(DwaOptions options) : options_(options) { options_.Validate(); }

double Dwa::Distance(const Point2& p) const {
  const Eigen::Vector2i c = distance_.WorldToCell(p);
  return distance_.InBounds(c.x(), c.y()) ? distance_.at(c.x(), c.y()) : -1.0;  // outside
}

namespace {

// `n` values spread evenly over [lo, hi], both ends included (hi alone for n = 1).
std::vector<double> Spread(double lo, double hi, int n) {
  if (n == 1 || hi - lo < 1e-12) return {hi};
  std::vector<double> out(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out[static_cast<size_t>(i)] = lo + (hi - lo) * i / (n - 1);
  return out;
}

Pose2 Arc(const Pose2& p, double v, double w, double dt) {
  if (std::abs(w) < 1e-9)
    return {p.x + v * dt * std::cos(p.theta), p.y + v * dt * std::sin(p.theta), p.theta};
  const double th = p.theta + w * dt;
  return {p.x + v / w * (std::sin(th) - std::sin(p.theta)),
          p.y - v / w * (std::cos(th) - std::cos(p.theta)), NormalizeAngle(th)};
}

}  // namespace

Dwa::Cycle Dwa::MakeCycle(const Pose2& pose, const Pose2& target,
                          const std::vector<Point2>& path) const {
  const DwaOptions& o = options_;
  Cycle c;
  c.start = Distance(pose.position());
  c.target = target.position();
  // DWA scores against the part of the path inside the local costmap.
  const Box2 window = distance_.Extent();
  for (const Point2& q : path)
    if (!(q.x() < window.min.x() || q.y() < window.min.y() || q.x() > window.max.x() ||
          q.y() > window.max.y()))
      c.path.push_back(q);
  // The nose is drawn to a point forward_point_distance beyond the target, seen from the robot,
  // and kept on the path only while the robot is farther than that from the target (nearer,
  // it destabilises the approach; base_local_planner does the same).
  const Point2 to_target = target.position() - pose.position();
  const double target_distance = to_target.norm();
  c.front_target =
      target.position() + (target_distance > 1e-9
                               ? Point2(o.forward_point_distance * to_target / target_distance)
                               : Point2(0.0, 0.0));
  c.align = target_distance > o.forward_point_distance;
  return c;
}

void Dwa::Score(DwaTrajectory& t, const Cycle& c) const {
  const DwaOptions& o = options_;
  double occ = 0.0;
  // A pose closer than the robot radius rejects the trajectory, unless the robot already stands
  // that close (the field is quantised to cells) and the pose is no closer than the start.
  for (const Pose2& p : t.poses) {
    const double d = Distance(p.position());
    if (d < 0.0 || (d < o.robot_radius && d < c.start)) return;  // t.valid stays false
    if (d < o.inflation_radius)
      occ = std::max(occ, 252.0 * std::exp(-o.cost_scaling * (d - o.robot_radius)));
  }
  const Pose2& end = t.poses.back();
  const Point2 front =
      end.position() + o.forward_point_distance * Point2(std::cos(end.theta), std::sin(end.theta));
  double path_end = HUGE_VAL, path_front = HUGE_VAL;
  for (const Point2& q : c.path) {
    path_end = std::min(path_end, (q - end.position()).squaredNorm());
    path_front = std::min(path_front, (q - front).squaredNorm());
  }
  if (c.path.empty()) path_end = path_front = 0.0;  // no path in view: the goal alone
  const double goal_end = (c.target - end.position()).norm();
  const double goal_front = (c.front_target - front).norm();
  const double align = c.align ? std::sqrt(path_front) : 0.0;
  t.cost = 0.5 * o.path_distance_bias * (std::sqrt(path_end) + align) +
           0.5 * o.goal_distance_bias * (goal_end + goal_front) + o.occdist_scale * occ;
  t.valid = true;
}

VelocityCommand Dwa::Compute(const Pose2& pose, const Pose2& target,
                             const std::vector<Point2>& path) {
  const DwaOptions& o = options_;
  const double v_lo = std::max(0.0, std::min(o.v_max, v0_) - o.a_max * o.sim_period);
  const double v_hi = std::min(o.v_max, std::max(0.0, v0_) + o.a_max * o.sim_period);
  const double w_lo = std::max(-o.w_max, std::min(o.w_max, w0_) - o.alpha_max * o.sim_period);
  const double w_hi = std::min(o.w_max, std::max(-o.w_max, w0_) + o.alpha_max * o.sim_period);
  trajectories_.clear();
  const Cycle cycle = MakeCycle(pose, target, path);
  const DwaTrajectory* best = nullptr;
  for (double v : Spread(v_lo, v_hi, o.vx_samples))
    for (double w : Spread(w_lo, w_hi, o.vth_samples)) {
      DwaTrajectory t{v, w, {}, false, 0.0};
      const int steps =
          std::max(1, static_cast<int>(std::ceil(std::max(v * o.sim_time / o.sim_granularity,
                                                          std::abs(w) * o.sim_time / 0.1))));
      const double dt = o.sim_time / steps;
      t.poses.reserve(static_cast<size_t>(steps) + 1);
      t.poses.push_back(pose);
      for (int s = 1; s <= steps; ++s) t.poses.push_back(Arc(pose, v, w, dt * s));
      Score(t, cycle);
      trajectories_.push_back(std::move(t));
    }
  for (const DwaTrajectory& t : trajectories_)  // standing still is no candidate
    if (t.valid && (t.v != 0.0 || t.w != 0.0) && (!best || t.cost < best->cost)) best = &t;
  chosen_ = -1;
  if (!best) {
    v0_ = w0_ = 0.0;
    return {0.0, 0.0, false};
  }
  v0_ = best->v;
  w0_ = best->w;
  chosen_ = static_cast<int>(best - trajectories_.data());
  return {best->v, best->w, true};
}

}  // namespace imaginav::planning
