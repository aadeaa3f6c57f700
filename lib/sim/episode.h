// One navigation episode: the robot drives a map path's goals in order. Every scan period the
// semantic laser scans, the agent fills the imagination (none, dilate, oracle, or a U-Net), and
// both are fused into the FusedMap; the global costmap (walls known in advance, like a static
// map, plus the fused occupancy) feeds A*, replanned periodically and whenever the path becomes
// blocked; the local rolling-window costmap's distance field feeds the elastic band, whose
// first segment gives the velocity command. Simulated time only: nothing waits for computation.
// The episode ends at the last goal, at a collision, when no path exists for `no_path_timeout`
// or at `timeout`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "imagination/imaginer.h"
#include "mapping/costmap.h"
#include "mapping/fused_map.h"
#include "planning/astar.h"
#include "planning/elastic_band.h"
#include "sensing/semantic_laser.h"
#include "sim/robot.h"
#include "world/map.h"

namespace imaginav::sim {

struct EpisodeOptions {
  double scan_rate = 5.0;         // [Hz], (0, 100]
  double control_rate = 10.0;     // [Hz], (0, 100]
  int substeps = 5;               // integration steps per control cycle [1, 100]
  double timeout = 600.0;         // simulated [s], > 0
  double goal_tolerance = 0.2;    // [m], > 0
  double replan_period = 1.0;     // [s], > 0
  double no_path_timeout = 20.0;  // [s], > 0
  double local_size = 5.0;        // rolling window side [m], [1, 20]
  double lookahead = 2.0;         // band goal distance along the global path [m], > 0
  double dilate_radius = 0.25;    // `dilate` agent: radius around object returns [m], >= 0
  unsigned long long seed = 1;    // laser noise
  sensing::LaserOptions laser;
  RobotLimits robot;
  mapping::FusedMapOptions fused;
  mapping::CostmapOptions costmap;
  planning::AStarOptions astar;
  planning::ElasticBandOptions band;
  void Validate() const;
};

struct Agent {
  std::string name = "none";  // none | dilate | oracle | a model name
  const imagination::Imaginer* model = nullptr;
};

struct EpisodeResult {
  bool success = false;
  std::string reason;  // goal_reached | collision | timeout | no_path
  int goals_reached = 0;
  double path_length = 0.0;  // [m]
  double duration = 0.0;     // simulated [s]
  double average_velocity = 0.0;
  double time_under_objects = 0.0;  // [s]
  double share_under_objects = 0.0;
  int collisions = 0;
  double min_clearance = 0.0;                          // robot disk to legs and walls [m]
  double compute_mean_ms = 0.0, compute_p95_ms = 0.0;  // wall time per control cycle
  int replans = 0, recoveries = 0;
  std::vector<Pose2> trajectory;  // one pose per control cycle
};

EpisodeResult RunEpisode(const world::Map& map, const world::MapPath& path, const Agent& agent,
                         const EpisodeOptions& options);

}  // namespace imaginav::sim
