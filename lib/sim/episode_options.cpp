#include "sim/episode_options.h"

#include <algorithm>

#include "core/options.h"

namespace imaginav::sim {

void EpisodeOptions::Validate() const {
  const std::string o = "episode options";
  RequireRange(o, "scan_rate", scan_rate, 1e-3, 100.0);
  RequireRange(o, "imagination_rate", imagination_rate, 1e-3, scan_rate);
  RequireRange(o, "control_rate", control_rate, 1e-3, 100.0);
  RequireIntRange(o, "substeps", substeps, 1, 100);
  // Every timeout is bounded: an unreachable goal must end (one simulated day at most).
  RequireRange(o, "timeout", timeout, 1e-3, 86400.0);
  RequireRange(o, "goal_tolerance", goal_tolerance, 1e-3, 5.0);
  RequireRange(o, "replan_period", replan_period, 1e-3, timeout);
  RequireRange(o, "no_path_timeout", no_path_timeout, 1e-3, 86400.0);
  supervisor.Validate(o);
  RequireRange(o, "local_size", local_size, 1.0, 20.0);
  RequirePositive(o, "lookahead", lookahead);
  RequireNonNegative(o, "dilate_radius", agent.dilate_radius);
  RequireRange(o, "start_jitter_xy", start_jitter_xy, 0.0, 1.0);
  RequireRange(o, "start_jitter_deg", start_jitter_deg, 0.0, 180.0);
  RequireRange(o, "observation.pose_noise", pose_noise, 0.0, 1.0);
  RequireOneOf(o, "precision", precision, {"fp32", "bf16", "auto"});
  imagination::ParsePostProcessing(postprocess, "postprocess");
  planning::ParseGlobalPlanner(global_planner, "global_planner");
  planning::ParseLocalPlanner(local_planner, "local_planner");
  laser.Validate();
  robot.Validate();
  Resolve();
}

EpisodeOptions EpisodeOptions::Resolve() const {
  EpisodeOptions r = *this;
  r.costmap.ApplyRobot(robot);
  r.band.ApplyRobot(robot);
  r.dwa.ApplyRobot(robot);
  r.dwa.sim_period = 1.0 / control_rate;
  r.dwa.inflation_radius = std::max(costmap.inflation_radius, robot.radius);
  r.dwa.cost_scaling = costmap.cost_scaling;
  r.fused.max_range = laser.range_max;
  r.agent.imaginer.precision = imagination::ParsePrecision(precision, "precision");
  r.precision = imagination::PrecisionName(r.agent.imaginer.precision);
  r.agent.imaginer.postprocess = imagination::ParsePostProcessing(postprocess, "postprocess");
  r.agent.Validate();
  r.fused.Validate();
  r.costmap.Validate();
  r.astar.Validate();
  r.band.Validate();
  r.dwa.Validate();
  return r;
}

mapping::CostmapOptions EpisodeOptions::GlobalCostmap() const {
  mapping::CostmapOptions c = costmap;
  c.inscribed_radius = std::max(c.inscribed_radius, band.min_obstacle_dist);
  c.inflation_radius = std::max(c.inflation_radius, c.inscribed_radius);
  return c;
}

planning::GlobalPlanningOptions EpisodeOptions::GlobalPlanning() const {
  planning::GlobalPlanningOptions g;
  g.resolution = fused.resolution;
  g.costmap = GlobalCostmap();
  g.planner = planning::ParseGlobalPlanner(global_planner, "global_planner");
  g.astar = astar;
  return g;
}

}  // namespace imaginav::sim
