#include "sim/episode_options.h"

#include <algorithm>

#include "core/options.h"

namespace imaginav::sim {

void EpisodeOptions::Declare(OptionTable& t) {
  // Every timeout is bounded: an unreachable goal must end (one simulated day at most).
  const Range period = Range::Closed(1e-3, 86400.0);
  t.Number("scan_rate", scan_rate, "Hz", Range::Closed(1e-3, 100.0), "scans per second")
      .Number("imagination_rate", imagination_rate, "Hz", Range::Closed(1e-3, 100.0),
              "imaginations per second; <= scan_rate")
      .Number("control_rate", control_rate, "Hz", Range::Closed(1e-3, 100.0),
              "control cycles per second")
      .Integer("substeps", substeps, Range::Closed(1, 100), "integration steps per control cycle")
      .Number("timeout", timeout, "s", period, "simulated seconds per episode")
      .Number("goal_tolerance", goal_tolerance, "m", Range::Closed(1e-3, 5.0),
              "goal reached within")
      .Number("replan_period", replan_period, "s", period, "global replanning period; <= timeout")
      .Number("no_path_timeout", no_path_timeout, "s", period,
              "give up after this long without a path")
      .Group("", supervisor)
      .Number("local_size", local_size, "m", Range::Closed(1.0, 20.0), "local costmap side")
      .Number("lookahead", lookahead, "m", Range::Positive(),
              "local planner target distance along the global path")
      .Group("", agent)
      .Number("start_jitter_xy", start_jitter_xy, "m", Range::Closed(0.0, 1.0),
              "start position jitter per axis, uniform in +-value, drawn from the seed")
      .Number("start_jitter_deg", start_jitter_deg, "deg", Range::Closed(0.0, 180.0),
              "start heading jitter, uniform in +-value, drawn from the seed")
      .Number("observation.pose_noise", pose_noise, "", Range::Closed(0.0, 1.0),
              "memory agents: odometry drift of the poses the semantic memory is kept at, in "
              "metres and radians per metre driven (docs/agents.md); 0: exact odometry")
      .Enum("precision", precision, imagination::PrecisionNames(),
            "network arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units)")
      .Enum("postprocess", postprocess, imagination::PostProcessingNames(),
            "model agents' post-processing: calibrated (the model's), paper (the original "
            "code's: the object returns dilated 6 x 6, a 31 x 31 Gaussian of sigma 5 px, "
            "threshold 0.2; docs/training.md) or none (no mask, threshold 0.5)")
      .Group("laser", laser)
      .Group("robot", robot)
      .Group("fused", fused)
      .Group("costmap", costmap)
      .Enum("imagination_cost", imagination_cost, {"lethal", "graded"},
            "the imagination in the costmap: lethal (every imagined cell an obstacle, as in the "
            "paper) or graded (lethal only where confident and off the model's truth margin, a "
            "graded cost below; imagination_layer.*)")
      .Group("imagination_layer", imagination_layer)
      .Enum("global_planner", global_planner, planning::GlobalPlannerNames(),
            "global planner: astar (octile heuristic) or dijkstra (no heuristic, as move_base's "
            "NavFn)")
      .Enum("local_planner", local_planner, planning::LocalPlannerNames(),
            "local planner: band (timed elastic band) or dwa (dynamic window approach)")
      .Group("astar", astar)
      .Group("", local);
}

void EpisodeOptions::Validate() const {
  const std::string o = "episode options";
  ValidateDeclared(*this, o);  // every field, named as the experiment files name it
  RequireRange(o, "imagination_rate", imagination_rate, 1e-3, scan_rate);
  RequireRange(o, "replan_period", replan_period, 1e-3, timeout);
  if (costmap.inflation_radius < robot.radius)  // the costmap's inscribed radius is the robot's
    throw ValidationError(o, "costmap.inflation_radius", FormatValue(costmap.inflation_radius),
                          "must be >= robot.radius (" + FormatValue(robot.radius) + ")");
  // A plan ending farther from the goal than goal_tolerance could never reach it.
  if (astar.goal_tolerance >= goal_tolerance)
    throw ValidationError(o, "astar.goal_tolerance", FormatValue(astar.goal_tolerance),
                          "must be < goal_tolerance (" + FormatValue(goal_tolerance) + ")");
  laser.Validate();
  robot.Validate();
  Resolve();
}

EpisodeOptions EpisodeOptions::Resolve() const {
  EpisodeOptions r = *this;
  r.costmap.ApplyRobot(robot);
  r.local.Apply(robot, 1.0 / control_rate, costmap);
  r.fused.max_range = laser.range_max;
  r.precision = imagination::Resolved(precision);
  r.agent.imaginer.precision = r.precision;
  r.agent.imaginer.postprocess = postprocess;
  r.agent.Validate();
  r.fused.Validate();
  r.costmap.Validate();
  r.imagination_layer.Validate();
  if (r.imagination_layer.lethal_probability <= r.fused.occupancy_threshold)
    throw ValidationError(
        "episode options", "imagination_layer.lethal_probability",
        FormatValue(r.imagination_layer.lethal_probability),
        "must be > fused.occupancy_threshold (" + FormatValue(r.fused.occupancy_threshold) + ")");
  r.astar.Validate();
  r.local.Validate();
  return r;
}

mapping::CostmapOptions EpisodeOptions::GlobalCostmap() const {
  mapping::CostmapOptions c = costmap;
  c.inscribed_radius = std::max(c.inscribed_radius, local.band.min_obstacle_dist);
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
