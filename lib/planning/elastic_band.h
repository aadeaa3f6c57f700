// Timed elastic band (Roesmann et al., "Trajectory modification considering dynamic constraints
// of autonomous robots", 2012) optimised with Ceres. Variables: poses (x, y, theta) and the time
// steps dT between them; the first pose is fixed at the robot, the last at a look-ahead point on
// the global path. Every penalty is a one-sided hinge (squared by the least-squares solver)
// times its weight:
//   velocity      |d| / dT <= v_max, |dtheta| / dT <= w_max
//   acceleration  |v2 - v1| / ((dT1 + dT2) / 2) <= a_max (and the angular analogue)
//   kinematics    non-holonomic: (cos th_i + cos th_j) dy - (sin th_i + sin th_j) dx = 0;
//                 forward drive: (dx, dy) . (cos th_i, sin th_i) >= 0
//   obstacles     dist(pose) >= min_obstacle_dist, and a weak term up to inflation_dist; the
//                 distance comes from the local costmap's distance field through
//                 ceres::BiCubicInterpolator, so it is differentiable
//   path          each pose is pulled toward its nearest point on the global path (via points)
//   graded        w_graded * the local window's graded cost at the pose (the graded imagination,
//                 SetGradedCost), bicubic as the distance
//   time          sum of dT (time optimality)
// Outer iterations resize the band toward dt_ref (+- dt_hysteresis), reassign path points and
// double the obstacle weight; each runs a few Levenberg-Marquardt iterations. The band is
// warm-started from the previous cycle.
// With `turn_in_place` (TEB's treatment of orientation) rotation is part of the band: a band
// toward a goal behind the robot begins with poses that turn on the spot within w_max, a stretch
// of poses at one place that winds a full turn is unwound, and a first segment that points
// backwards for a robot that cannot reverse turns on the spot instead of being refused.
// With `candidates` > 1 (TEB's homotopy class planning) the band keeps alternatives besides
// the one that follows the global path: each is started through a via point on the other side
// of the obstacle nearest the chord, pulled toward its own polyline through that point instead
// of the global path, and kept only while it
// lies in a homotopy class of its own (SameHomotopyClass); the band drives the feasible one of
// least cost (its time plus its obstacle violation), switching only when that is below
// `switch_ratio` times the current one's.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/grid2d.h"
#include "core/options.h"
#include "core/robot.h"
#include "planning/local_planner.h"

namespace ceres {
class Context;
class Problem;
}  // namespace ceres

namespace imaginav::planning {

// The line search of the band's Ceres solves (band.line_search: bisection, cubic or none).
enum class LineSearch { kBisection, kCubic, kNone };

struct ElasticBandOptions {
  double dt_ref = 0.3;         // [s], > 0
  double dt_hysteresis = 0.1;  // [s], [0, dt_ref)
  int min_poses = 3;           // [3, 200]
  int max_poses = 60;          // [min_poses, 500]
  // The robot's limits (an episode sets them from its RobotDescription), > 0.
  double v_max = RobotDescription{}.v_max;          // [m/s]
  double w_max = RobotDescription{}.w_max;          // [rad/s]
  double a_max = RobotDescription{}.a_max;          // [m/s^2]
  double alpha_max = RobotDescription{}.alpha_max;  // [rad/s^2]
  double min_obstacle_dist = 0.15;                  // [m], >= 0
  double inflation_dist = 0.35;                     // [m], >= min_obstacle_dist
  double w_velocity = 50.0, w_angular_velocity = 10.0;
  double w_acceleration = 1.0, w_angular_acceleration = 1.0;
  double w_nonholonomic = 1000.0, w_forward = 100.0;  // forward: the robot cannot reverse
  double w_obstacle = 50.0, w_inflation = 0.1;
  double w_path = 1.0, w_time = 1.0;
  double w_graded = 0.0;     // the graded cost of the local window (SetGradedCost); 0: not weighed
  int outer_iterations = 2;  // [1, 50]; warm-started, two suffice at 10 Hz
  int inner_iterations = 5;  // [1, 100]
  // The projected line search Ceres runs along each step while dT is bounded below:
  // "bisection" (step halving, the residuals only), "cubic" (Ceres' default: a cubic fit that
  // also evaluates the Jacobians at every trial step; the band's behaviour before
  // docs/performance.md) or "none" (the step is projected onto the bound; faster still, but the
  // band then stalls on a pose sequence crossing an obstacle's centre).
  LineSearch line_search = LineSearch::kBisection;
  bool turn_in_place = true;  // rotation as part of the band (above); false: the band before
  int candidates = 1;         // bands in distinct homotopy classes, [1, 4]
  double switch_ratio = 0.8;  // an alternative replaces the driven band below this cost ratio
  int feasibility_poses = 5;  // poses checked against the costmap, [1, 100]
  double robot_radius = RobotDescription{}.radius;  // for the feasibility check [m]
  void Declare(OptionTable& t);
  void Validate() const;
  // Takes the robot's limits and radius.
  void ApplyRobot(const RobotDescription& robot);
};

struct BandState {
  std::vector<Pose2> poses;
  std::vector<double> dts;  // poses.size() - 1
};

struct BandResult {
  VelocityCommand command;  // from the first segment, saturated; feasible: the first poses are free
  BandState band;
  double final_cost = 0.0;
  int candidates = 1;  // bands optimised this cycle
  int chosen = 0;      // 0: the band that follows the global path; k: the k-th alternative
};

// Whether two bands with the same ends lie in one homotopy class with respect to `obstacles`:
// the closed loop of `a` followed by `b` reversed winds around none of the points.
bool SameHomotopyClass(const std::vector<Pose2>& a, const std::vector<Pose2>& b,
                       const std::vector<Point2>& obstacles);

// Unwinds every stretch of poses at one place (steps below 1 cm) whose heading winds more than
// half a turn beyond the direct rotation between its ends: its headings become the direct
// interpolation. Returns whether a stretch was unwound.
bool UnwindBand(BandState& band);

class ElasticBand : public LocalPlanner {
 public:
  explicit ElasticBand(ElasticBandOptions options = {});
  ~ElasticBand() override;
  const ElasticBandOptions& options() const { return options_; }

  // Distance [m] from each cell to the nearest obstacle of the local costmap.
  void SetDistanceField(const GridF& distance);
  // Optimises from `start` toward `goal`, following `path` (world points). Warm-started from the
  // previous call unless `reset` or the goal moved far.
  BandResult Optimize(const Pose2& start, const Pose2& goal, const std::vector<Point2>& path,
                      bool reset = false);

  // LocalPlanner: the distance field, Optimize's first segment as the command, and a reset.
  void SetCostmap(const GridF& distance) override { SetDistanceField(distance); }
  void SetGradedCost(const GridF& cost) override;
  VelocityCommand Compute(const Pose2& pose, const Pose2& target,
                          const std::vector<Point2>& path) override;
  void Reset() override {
    state_ = {};
    alternatives_.clear();
    guides_.clear();
  }
  std::vector<Pose2> LocalPlan() const override { return state_.poses; }
  // The alternative bands kept besides the driven one (empty ones are being started anew).
  const std::vector<BandState>& alternatives() const { return alternatives_; }
  // Distance field value at p (bicubic), for tests.
  double Distance(const Point2& p) const;

 private:
  struct Field;
  // One band's optimisation from its present state (outer iterations and the command).
  BandResult Solve(BandState& b, const std::vector<Point2>& path);
  // The residual blocks of a band with poses `x` and time steps `dt` (band_terms.h), the
  // obstacle term weighed `w_obs`.
  void BuildGraph(ceres::Problem& problem, std::vector<std::array<double, 3>>& x,
                  std::vector<double>& dt, const std::vector<Point2>& path, double w_obs) const;
  // One Ceres solve of the band's graph; returns its final cost.
  double OptimizeGraph(BandState& b, const std::vector<Point2>& path, double w_obs) const;
  // Whether the band's first poses keep the robot disk off obstacles.
  bool IsFeasible(const BandState& b) const;
  // The command of the first segment, saturated (a turn on the spot where it points backwards).
  VelocityCommand FirstCommand(const BandState& b) const;
  // Warm start of `b` toward the new ends, or a fresh band; false when it had to start afresh.
  bool Prepare(BandState& b, const Pose2& start, const Pose2& goal, bool reset) const;
  // A band from start to goal through a via point on the side of the nearest obstacle the
  // driven band does not take, and `guide` the polyline through it (the alternative is pulled
  // toward it as the driven band toward the global path); empty when no free via point is found.
  BandState Alternative(const Pose2& start, const Pose2& goal, const std::vector<Point2>& obstacles,
                        std::vector<Point2>* guide) const;
  // The cost that ranks candidates: time plus a large multiple of the obstacle violation.
  double RankCost(const BandState& b) const;
  // The local window's obstacle cells (every second one), for the homotopy checks.
  std::vector<Point2> ObstaclePoints() const;
  // A bicubic field over a grid's values (the distance field, the graded cost).
  static std::unique_ptr<Field> MakeField(const GridF& grid);
  ElasticBandOptions options_;
  std::unique_ptr<ceres::Context> context_;
  std::unique_ptr<Field> field_;
  std::unique_ptr<Field> graded_;  // the graded cost, when given and weighed
  BandState state_;
  std::vector<BandState> alternatives_;
  std::vector<std::vector<Point2>> guides_;  // each alternative's polyline through its via point
};

}  // namespace imaginav::planning
