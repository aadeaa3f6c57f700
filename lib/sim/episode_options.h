// The options of a navigation episode, grouped by the part that reads them. The robot and the
// laser are described once; Resolve() derives from them what the planners and the fused map
// must agree on (the inscribed radius, the local planner's limits and footprint, the range up to
// which beams without return clear). sim/episode_config.h lists the settable fields by name.
#pragma once

#include "core/robot.h"
#include "imagination/agent.h"
#include "mapping/costmap.h"
#include "mapping/fused_map.h"
#include "mapping/layered_costmap.h"
#include "planning/astar.h"
#include "planning/elastic_band.h"
#include "planning/planners.h"
#include "sensing/semantic_laser.h"
#include "sim/supervisor.h"

namespace imaginav::sim {

// imagination_cost: lethal or graded (below).
enum class ImaginationCost { kLethal, kGraded };

struct EpisodeOptions {
  double scan_rate = 5.0;  // [Hz], (0, 100]
  // The agent imagines on every k-th scan, k = round(scan_rate / imagination_rate): between two
  // imaginations the robot moves at most 9 cm, and the fused map keeps what it imagined.
  double imagination_rate = 2.5;  // [Hz], (0, scan_rate]
  double control_rate = 10.0;     // [Hz], (0, 100]
  int substeps = 5;               // integration steps per control cycle [1, 100]
  double timeout = 600.0;         // simulated [s], > 0
  double goal_tolerance = 0.2;    // [m], > 0
  double replan_period = 1.0;     // [s], > 0
  double no_path_timeout = 20.0;  // [s], > 0
  double local_size = 5.0;        // rolling window side [m], [1, 20]
  double lookahead = 2.0;         // local planner target distance along the global path [m], > 0
  // The seed draws the laser noise and the start pose's jitter: the robot starts at the path's
  // start moved by uniform offsets in [-start_jitter_xy, start_jitter_xy] per axis and
  // [-start_jitter_deg, start_jitter_deg] in heading (redrawn where the robot would touch a wall
  // or a leg). Both 0: every seed starts exactly at the path's start, as in the paper.
  unsigned long long seed = 1;
  double start_jitter_xy = 0.05;  // [m], [0, 1]
  double start_jitter_deg = 5.0;  // [deg], [0, 180]
  // Memory agents: odometry drift of the poses the semantic memory is kept at, in metres and
  // radians per metre driven (sensing::OdometryDrift; drawn from its own generator, so the
  // laser noise and the start do not change with it). 0: exact odometry. [0, 1]
  double pose_noise = 0.0;
  // The networks' arithmetic: fp32, bf16 or auto (bf16 where the CPU has bf16 units; on the dev
  // maps bf16 changes no model's IoU by more than 0.001). Resolve() turns auto into the choice.
  imagination::Precision precision = imagination::Precision::kAuto;
  // The model agents' post-processing: calibrated (each model's own mask and threshold), paper
  // (sigma 5 px, 31 x 31 kernel, threshold 0.2) or none (no mask, threshold 0.5).
  imagination::PostProcessing postprocess = imagination::PostProcessing::kCalibrated;
  RobotDescription robot;
  sensing::LaserOptions laser;
  imagination::AgentOptions agent;  // dilate_radius; the agent itself is built by MakeAgent
  SupervisorOptions supervisor;
  mapping::FusedMapOptions fused;
  mapping::CostmapOptions costmap;  // inscribed_radius comes from the robot
  // The imagination layer of the costmap: lethal (every imagined cell an obstacle, as in the
  // paper) or graded (mapping::ImaginationCostLayer: lethal only where confident and off the
  // model's truth margin, a graded cost below, with the options of `imagination_layer`).
  ImaginationCost imagination_cost = ImaginationCost::kLethal;
  mapping::ImaginationCostOptions imagination_layer;
  // The planners, by name (planning/planners.h): global astar or dijkstra, local band or dwa.
  // Each reads its own group; the defaults are the paper's A* and timed elastic band.
  std::string global_planner = "astar";
  std::string local_planner = "band";
  planning::AStarOptions astar;
  // Each local planner's group ("band.*", "dwa.*"): limits and footprint come from the robot,
  // DWA's period and inflation from the control rate and the costmap.
  planning::LocalPlannerOptions local;

  // Every field of every part, declared once (core/options.h), named as the experiment files and
  // the flags name them: the parts' groups are "laser.", "robot.", "fused.", "costmap.",
  // "astar.", "band.", "dwa." and "imaginer."; the supervisor's and dilate_radius have no prefix.
  // The seed is not an option (each episode's comes from its experiment or --seed).
  void Declare(OptionTable& t);
  // Checks every field and the resolved parts; throws ValidationError naming the field.
  void Validate() const;
  // A copy with the derived fields set from the robot and the laser:
  //   costmap.inscribed_radius = robot.radius
  //   band.v_max, w_max, a_max, alpha_max = the robot's; band.robot_radius = robot.radius
  //   dwa: the same limits and radius, sim_period = 1 / control_rate, and the costmap's
  //        inflation_radius and cost_scaling
  //   fused.max_range = laser.range_max
  //   precision (auto -> fp32 or bf16) and agent.imaginer.precision
  //   agent.imaginer.postprocess from postprocess
  // and the parts validated.
  EpisodeOptions Resolve() const;
  // The global costmap A* plans on: inscribed at least the band's minimum obstacle distance, so
  // that A* never routes through a gap the band refuses (of resolved options).
  mapping::CostmapOptions GlobalCostmap() const;
  // The global costmap's lattice (the fused map's), its inflation and the global planner (of
  // resolved options).
  planning::GlobalPlanningOptions GlobalPlanning() const;
};

}  // namespace imaginav::sim
