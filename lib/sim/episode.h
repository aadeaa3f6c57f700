// One navigation episode: the robot drives a map path's goals in order, one control cycle at a
// time, in simulated time only (nothing waits for computation). A cycle:
//
//   sense     every scan period the semantic laser scans; the scan is fused into the laser slice
//             of the FusedMap and its near returns go to the supervisor's safety filter
//   imagine   every k-th scan the Agent turns the 60 x 60 observation into an imagination window,
//   fuse      fused into the imagination slice
//   plan      the global planner (A* or Dijkstra) on the LayeredCostmap's inflated global costmap
//             (layers walls, laser, imagination lethal, keep-out zones), periodically and when
//             the path is blocked; with no way around the imagination, a fallback plan treats
//             the imagination layer as soft (costly, not lethal)
//   local     the LocalPlanner (the Ceres elastic band or DWA) on the local window's distance
//             field
//   safety    the Supervisor passes, cuts or overrides the command (safety filter, recovery)
//   step      the differential drive integrates the command in substeps, checking contacts
//
// The episode ends at the last goal, at a collision, when no path exists for `no_path_timeout`,
// when the robot gets no closer to its goal for `progress_timeout` or spends its recoveries
// (`max_recoveries`, `max_episode_recoveries`: both `stuck`, with the reason as an event), or at
// `timeout`.
#pragma once

#include <memory>

#include "imagination/agent.h"
#include "mapping/fused_map.h"
#include "mapping/layered_costmap.h"
#include "planning/astar.h"
#include "planning/local_planner.h"
#include "planning/planners.h"
#include "sensing/memory.h"
#include "sensing/semantic_laser.h"
#include "sim/episode_options.h"
#include "sim/metrics.h"
#include "sim/robot.h"
#include "sim/supervisor.h"
#include "world/map.h"

namespace imaginav::sim {

// Wall-clock time of the stages of the control cycles run so far: where a cycle's time goes.
struct StageProfile {
  enum Stage { kSense, kFuse, kImagine, kPlan, kCostmap, kLocal, kSafety, kStep, kStages };
  static const char* Name(int stage);  // sense, fuse, imagine, plan, costmap, local, safety, step
  double ms[kStages] = {};             // summed over the cycles [ms]
  long cycles = 0;
  double PerCycle(int stage) const { return cycles ? ms[stage] / static_cast<double>(cycles) : 0; }
};

// The most cells of the fused map's dense mirror (the map and the laser's reach around it at
// fused.resolution): 16 Mi cells, 256 MiB. CheckEpisodeStart refuses options beyond it.
constexpr double kMaxFusedCells = 16.0 * 1024 * 1024;

// The shared pose validator (world::Map::CheckRobotPose) on the path's start for this
// episode's robot: throws ValidationError naming the map file, the path and the radius when the
// robot there would overlap a wall or a leg (before, such a start ran and became a collision).
void CheckEpisodeStart(const world::Map& map, const world::MapPath& path,
                       const EpisodeOptions& options);

// The start of an episode: the path's start jittered as options.start_jitter_* say, from a
// stream of the seed of its own (the laser noise's stream stays as it was). A draw where the
// robot would overlap a wall or a leg is redrawn, up to 100 times, then the path's start is used.
Pose2 JitteredStart(const world::Map& map, const world::MapPath& path,
                    const EpisodeOptions& options);

// The length [m] of the shortest way from `start` through `goals` in order that keeps the robot
// clear of every wall, leg and object top: A* without cost weighting on the true footprints,
// inflated like the global costmap (options resolved). 0 when some goal cannot be reached.
double ShortestPathLength(const world::Map& map, const Point2& start,
                          const std::vector<Point2>& goals, const EpisodeOptions& options);

// What happened to the robot besides driving, as an observer's timeline sees it.
enum class EpisodeEvent {
  kGoal,      // a goal reached (detail: its number, from 1)
  kFallback,  // a fallback plan: no way around the imagination, imagined cells made costly
              // (detail: why the plan avoiding it failed, goal_blocked or no_path)
  kKeepOut,   // stalled: a keep-out zone placed on the way ahead (detail: its centre)
  kRecovery,  // the supervisor began a recovery (detail: the behaviour and its cause, e.g.
              // "spin: infeasible"; causes infeasible, reverse, held)
  kSafety,    // the safety filter cut or stopped the command
  kNoPath,    // the global planner found no path
  kStuck,     // the episode ends stuck (detail: no progress for how long, or the recovery
              // limit reached)
};
const char* EpisodeEventName(EpisodeEvent e);  // goal, fallback, keep_out, recovery, ...

// What an episode reports while it runs, for recorders (a rosbag, a live ROS bridge). Times are
// simulated seconds since the start; each default does nothing. An observer changes nothing of
// the episode: results are the same with and without one.
class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // Before the first cycle: the true map and the global costmap's geometry.
  virtual void OnStart(const world::Map& /*map*/, const Grid8& /*walls*/) {}
  virtual void OnScan(double /*t*/, const sensing::Scan& /*scan*/) {}
  // After each scan is fused, and after each imagination step with its window.
  virtual void OnFused(double /*t*/, const mapping::FusedMap& /*fused*/) {}
  virtual void OnImagination(double /*t*/, const imagination::ImaginationWindow& /*window*/) {}
  // Each global plan that found a path (`fallback`: imagined cells were costly, not lethal).
  virtual void OnGlobalPlan(double /*t*/, const std::vector<Point2>& /*path*/, bool /*fallback*/) {}
  virtual void OnCycle(double /*t*/, const Cycle& /*cycle*/) {}
  virtual void OnEvent(double /*t*/, EpisodeEvent /*event*/, const std::string& /*detail*/) {}
  // Once, when the episode ends, with its reason and where the robot is.
  virtual void OnEnd(double /*t*/, EndReason /*reason*/, const Pose2& /*pose*/) {}
};

class Episode {
 public:
  // `map`, `path` and `agent` must outlive the episode. Throws ValidationError for bad options.
  // The planners are built from the options (global_planner, local_planner) unless given.
  Episode(const world::Map& map, const world::MapPath& path, const imagination::Agent& agent,
          const EpisodeOptions& options,
          std::unique_ptr<planning::LocalPlanner> local_planner = nullptr);
  ~Episode();
  Episode(const Episode&) = delete;
  Episode& operator=(const Episode&) = delete;

  // Reports what happens to `observer` (which must outlive the episode) beside any observer
  // added before; before the first Step.
  void AddObserver(EpisodeObserver* observer);
  // Runs one control cycle. Returns false once the episode has ended (and from then on).
  bool Step();
  bool done() const { return ended_; }
  // The result so far, with its summary figures; call once the episode has ended.
  EpisodeResult Finish();

  const EpisodeOptions& options() const { return o_; }  // resolved
  const Pose2& pose() const { return robot_.pose(); }
  const mapping::LayeredCostmap& costmap() const { return *costmap_; }
  const Supervisor& supervisor() const { return supervisor_; }
  const StageProfile& profile() const { return profile_; }

 private:
  bool End(EndReason reason, double duration);
  void Sample(double t, double v, double w);
  bool ReachedGoal(double t);
  bool CheckProgress(double t, const Pose2& pose);
  void Sense(double t, const Pose2& pose);
  bool PlanGlobal(double t, const Pose2& pose);
  planning::VelocityCommand Control(double t, const Pose2& pose);
  bool Move(double v, double w);  // true on a collision

  const world::Map& map_;
  const world::MapPath& path_;
  const imagination::Agent& agent_;
  EpisodeOptions o_;
  Pose2 start_;
  sensing::SemanticLaser laser_;
  std::mt19937_64 rng_;
  mapping::FusedMap fused_;
  // The agent's observation; the drifting odometry only for a memory agent.
  sensing::ObservationBuilder observation_;
  std::unique_ptr<sensing::OdometryDrift> drift_;
  std::unique_ptr<mapping::LayeredCostmap> costmap_;
  const mapping::GridLayer* walls_ = nullptr;  // layers of costmap_
  mapping::KeepOutLayer* keep_out_ = nullptr;
  std::unique_ptr<planning::GlobalPlanner> global_planner_;
  std::unique_ptr<planning::LocalPlanner> local_;
  DiffDrive robot_;
  Supervisor supervisor_;
  double dt_;
  int scan_every_;
  long imagine_every_, scans_ = 0, cycle_ = 0;
  size_t goal_ = 0;
  planning::Plan plan_;
  double last_plan_ = -HUGE_VAL, no_path_since_ = -1.0;
  bool soft_imagination_ = false;    // the plan in use treats imagination as costly, not lethal
  bool graded_imagination_ = false;  // the local planner weighs the graded imagination
  Grid8 global_;
  double clearance_ = 0.0;  // contacts of the robot where it stands, updated as it moves
  bool under_ = false;
  std::vector<double> compute_ms_;
  StageProfile profile_;
  bool ended_ = false;
  EpisodeResult res_;
  std::vector<EpisodeObserver*> observers_;
  template <typename F>
  void Notify(F&& f) {
    for (EpisodeObserver* o : observers_) f(*o);
  }
  void Event(double t, EpisodeEvent e, const std::string& detail = "");
};

// Runs an episode to its end.
EpisodeResult RunEpisode(const world::Map& map, const world::MapPath& path,
                         const imagination::Agent& agent, const EpisodeOptions& options);

}  // namespace imaginav::sim
