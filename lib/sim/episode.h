// One navigation episode: the robot drives a map path's goals in order. Every scan period the
// semantic laser scans, the agent fills the imagination (none, dilate, oracle, or a U-Net), and
// both are fused into the FusedMap; the global costmap (walls known in advance, like a static
// map, plus the fused occupancy) feeds A*, replanned periodically and whenever the path becomes
// blocked; the local rolling-window costmap's distance field feeds the elastic band, whose
// first segment gives the velocity command. Simulated time only: nothing waits for computation.
// The episode ends at the last goal, at a collision, when no path exists for `no_path_timeout`
// for `no_path_timeout`, when the robot makes no progress toward its goal for
// `progress_timeout` (`stuck`), or at `timeout`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/io.h"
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
  double scan_rate = 5.0;  // [Hz], (0, 100]
  // The agent imagines on every k-th scan, k = round(scan_rate / imagination_rate): between two
  // imaginations the robot moves at most 9 cm, and the fused map keeps what it imagined.
  double imagination_rate = 2.5;   // [Hz], (0, scan_rate]
  double control_rate = 10.0;      // [Hz], (0, 100]
  int substeps = 5;                // integration steps per control cycle [1, 100]
  double timeout = 600.0;          // simulated [s], > 0
  double goal_tolerance = 0.2;     // [m], > 0
  double replan_period = 1.0;      // [s], > 0
  double no_path_timeout = 20.0;   // [s], > 0
  double progress_timeout = 60.0;  // ends as `stuck` when the goal got no 0.1 m closer [s], > 0
  // A robot without progress for `stall_timeout` marks a disk of `avoid_radius` on its path
  // ahead as blocked for the global planner (at most `max_avoids` times per goal), so that A*
  // routes around a gap the elastic band cannot pass.
  double stall_timeout = 15.0;  // [s], > 0
  double avoid_radius = 0.3;    // [m], [0.05, 2]
  int max_avoids = 4;           // [0, 100]
  double local_size = 5.0;      // rolling window side [m], [1, 20]
  double lookahead = 2.0;       // band goal distance along the global path [m], > 0
  double dilate_radius = 0.25;  // `dilate` agent: radius around object returns [m], >= 0
  // A command is cut to rotation only when driving it for `safety_horizon` would bring the disk
  // closer than `safety_margin` to a return of the last 10 scans (and closer than it is now).
  double safety_horizon = 0.2;  // [s], [0, 10]; 0 turns the check off
  double safety_margin = 0.01;  // [m], [0, 1]
  unsigned long long seed = 1;  // laser noise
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

// The agents that need no model, and the names of the shipped models.
bool IsBuiltinAgent(const std::string& name);
bool IsModelAgent(const std::string& name);  // unet60, unet60ext, unet100, unet100ext

// An agent with its model loaded from `models_dir`/NAME.pt (and NAME.yaml) when it needs one.
// Throws ValidationError naming `source` and `field` for an unknown agent name, and the loader's
// error for a missing or bad model.
struct LoadedAgent {
  std::unique_ptr<imagination::Imaginer> model;
  Agent agent;
};
LoadedAgent LoadAgent(const std::string& name, const std::string& models_dir,
                      const std::string& source, const std::string& field);

struct TrajectorySample {
  double t = 0.0;  // simulated [s]
  Pose2 pose;
  double v = 0.0, w = 0.0;  // commanded velocities of the cycle
  bool under_object = false;
  double clearance = 0.0;  // robot disk to legs and walls [m]
};

struct EpisodeResult {
  bool success = false;
  std::string reason;  // goal_reached | collision | timeout | no_path | stuck
  int goals_reached = 0;
  double path_length = 0.0;  // [m]
  double duration = 0.0;     // simulated [s]
  double average_velocity = 0.0;
  double time_under_objects = 0.0;  // [s]
  double share_under_objects = 0.0;
  int collisions = 0;
  double min_clearance = 0.0;                          // robot disk to legs and walls [m]
  double compute_mean_ms = 0.0, compute_p95_ms = 0.0;  // wall time per control cycle
  int replans = 0, recoveries = 0, avoided = 0;
  int fallback_plans = 0;  // plans that had to treat imagination as costly instead of lethal
  std::vector<TrajectorySample> trajectory;  // one sample per control cycle
  Grid8 global_costmap;                      // the last global costmap (ROS cost values)
  Grid8 imagination;                         // the imagination slice at the end (0/1)
  std::vector<Point2> global_path;           // the last global plan
};

// episode.csv: the columns, and a result's cells in that order (the caller ends the row, so it
// may append cells of its own).
const std::vector<std::string>& EpisodeColumns();
void AddEpisodeCells(CsvWriter& csv, const std::string& map, const std::string& path,
                     const std::string& agent, unsigned long long seed, const EpisodeResult& r);
// trajectory.csv: t, x, y, theta, v, omega, under_object, clearance; one row per control cycle.
std::string TrajectoryCsv(const EpisodeResult& r);

EpisodeResult RunEpisode(const world::Map& map, const world::MapPath& path, const Agent& agent,
                         const EpisodeOptions& options);

}  // namespace imaginav::sim
