// What an episode measures, described once. The metric table lists every episode.csv column
// after map, path, agent and seed: its name, unit, definition, how it is computed from an
// EpisodeResult and how the experiment tables summarise it. The episode CSV header, its cells,
// the aggregation in table_navigation.csv and the documentation all derive from it, so adding a
// metric is one row here. The trajectory table does the same for trajectory.csv.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/grid2d.h"
#include "core/io.h"
#include "core/paper.h"

namespace imaginav::sim {

enum class EndReason { kGoalReached, kCollision, kTimeout, kNoPath, kStuck };
// goal_reached, collision, timeout, no_path, stuck.
const char* EndReasonName(EndReason r);

// One control cycle, the one struct of it: the episode's trajectory keeps one per cycle (its
// local plan left empty), an observer is told each as it happens, and a record reads them back.
struct Cycle {
  double t = 0.0;             // simulated [s]
  Pose2 pose;                 // the true pose at the start of the cycle
  double v = 0.0, w = 0.0;    // the command of the cycle [m/s, rad/s]
  bool under_object = false;  // the robot's footprint overlaps an object's top
  double clearance = 0.0;     // robot disk to legs and walls [m]
  Pose2 odom;  // the pose the robot believes (odometry; equal to `pose` without drift)
  double robot_v = 0.0, robot_w = 0.0;  // the robot's velocities at the start [m/s, rad/s]
  // Wall-clock time of this cycle's stages before the robot moves (StageProfile's order, the
  // step excluded) [ms].
  std::array<double, 7> stage_ms{};
  std::vector<Pose2> local_plan;  // the local planner's motion (for observers and records)

  // A trajectory's sample: what the trajectory keeps of a cycle.
  static Cycle Sample(double t, const Pose2& pose, double v, double w, bool under_object,
                      double clearance) {
    Cycle c;
    c.t = t;
    c.pose = pose;
    c.v = v;
    c.w = w;
    c.under_object = under_object;
    c.clearance = clearance;
    return c;
  }
};

struct EpisodeResult {
  bool success = false;
  EndReason reason = EndReason::kTimeout;
  int goals_reached = 0;
  double path_length = 0.0;  // [m]
  double duration = 0.0;     // simulated [s]
  double average_velocity = 0.0;
  double time_under_objects = 0.0;  // [s]
  double share_under_objects = 0.0;
  int collisions = 0;
  double min_clearance = 0.0;                          // robot disk to legs and walls [m]
  double compute_mean_ms = 0.0, compute_p95_ms = 0.0;  // wall time per control cycle
  int replans = 0, recoveries = 0, keepouts = 0, safety_stops = 0;
  int fallback_plans = 0;      // plans that had to treat imagination as costly instead of lethal
  double fallback_time = 0.0;  // simulated time driven on such a plan [s]
  int imaginations = 0;
  double imagination_ms_mean = 0.0;  // wall time per imagination (network and fusion input)
  Pose2 start;                       // where the robot started (the path's start, jittered)
  double shortest_path = 0.0;        // [m], ShortestPathLength from `start`; 0 when none
  double spl = 0.0, safety_share = 0.0, jerk_rms = 0.0, curvature_mean = 0.0;  // see below
  std::vector<Cycle> trajectory;    // one sample per control cycle
  Grid8 global_costmap;             // the last global costmap (ROS cost values)
  Grid8 imagination;                // the imagination slice at the end (0/1)
  std::vector<Point2> global_path;  // the last global plan
};

// How table_navigation.csv summarises a metric over an agent's episodes. The vs-none forms are
// ratios to the `none` episode of the same map, path and seed, over the pairs where that
// episode's value is > 0.
enum class Aggregate { kMean, kSum, kMin, kCount, kVsNoneMean, kVsNoneMax, kVsNoneMin };

struct Summary {
  std::string row;  // the row of table_navigation.csv
  Aggregate how;
  int order;                                   // rows are listed by this
  double paper::Navigation::*paper = nullptr;  // the paper's Table III value, where it has one
};

// How the reports show a metric.
struct Presentation {
  std::string label;  // in words, for axis labels and captions; empty: the column's name
  int key = 0;        // position among summary.md's key metrics (1 first); 0: not one
  int box_plot = 0;   // position among the experiment's box plots (1 first); 0: none
};

struct Metric {
  enum class Kind { kReal, kInteger, kText };
  std::string column, unit, definition;
  Kind kind;
  std::function<double(const EpisodeResult&)> value;      // kReal and kInteger
  std::function<std::string(const EpisodeResult&)> text;  // kText
  std::vector<Summary> summaries;
  bool wall_clock = false;  // measured in wall time: machine dependent, never compared
  Presentation shown = {};
};

const std::vector<Metric>& EpisodeMetrics();
// The columns with a key (or box_plot) position, in that order.
std::vector<std::string> KeyMetrics();
std::vector<std::string> BoxPlotMetrics();

// The standard metrics, on a trajectory sampled once per control cycle.
// Success weighted by path length (Anderson et al. 2018): success * l / max(p, l) with l the
// shortest path and p the driven length; 0 without success or without a shortest path.
double Spl(bool success, double shortest, double driven);
// MRPB's safety: the share of samples (of time) with clearance below `distance` [m].
constexpr double kSafetyDistance = 0.1;
double SafetyShare(const std::vector<Cycle>& t, double distance);
// Root mean square of the commanded linear velocity's second time derivative [m/s^3].
double JerkRms(const std::vector<Cycle>& t);
// Mean Menger curvature [1/m] of consecutive positions at least 2 cm apart (the circle through
// three points; 0 on a straight line).
double CurvatureMean(const std::vector<Cycle>& t);

// episode.csv: map, path, agent, seed, then one column per metric.
const std::vector<std::string>& EpisodeColumns();
// A result's cells in that order (the caller ends the row, so it may append cells of its own).
void AddEpisodeCells(CsvWriter& csv, const std::string& map, const std::string& path,
                     const std::string& agent, unsigned long long seed, const EpisodeResult& r);

// trajectory.csv: one row per control cycle, the columns of TrajectoryColumns().
struct TrajectoryColumn {
  std::string name, unit;
  std::function<double(const Cycle&)> get;
  std::function<void(Cycle&, double)> set;
  bool integer = false;
};
const std::vector<TrajectoryColumn>& TrajectoryColumns();
std::string TrajectoryCsv(const std::vector<Cycle>& trajectory);
// Reads trajectory.csv by column name; throws ParseError naming `source` for a missing column.
std::vector<Cycle> ReadTrajectoryCsv(const std::string& text, const std::string& source);

}  // namespace imaginav::sim
