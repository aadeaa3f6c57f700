#include "planning/elastic_band.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "core/options.h"
#include "planning/band_terms.h"

namespace imaginav::planning {

using namespace band_terms;

void ElasticBandOptions::ApplyRobot(const RobotDescription& robot) {
  v_max = robot.v_max;
  w_max = robot.w_max;
  a_max = robot.a_max;
  alpha_max = robot.alpha_max;
  robot_radius = robot.radius;
}

void ElasticBandOptions::Declare(OptionTable& t) {
  // Up to 1e6: a squared residual of the band stays far within double's range there, and no
  // weight of TEB's or of this band's tuning comes near (beyond it Ceres fails to converge).
  const Range weight = Range::Closed(0.0, 1e6);
  t.Number("dt_ref", dt_ref, "s", Range::Positive(), "band reference time step")
      .Number("dt_hysteresis", dt_hysteresis, "s", Range::NonNegative(),
              "band time step hysteresis; < dt_ref")
      .Integer("min_poses", min_poses, Range::Closed(3, 200), "band poses at least")
      .Integer("max_poses", max_poses, Range::Closed(3, 500), "band poses at most; >= min_poses");
  DeclareRobotLimits(t, "band", v_max, w_max, a_max, alpha_max);
  t.Number("min_obstacle_dist", min_obstacle_dist, "m", Range::NonNegative(),
           "band obstacle distance")
      .Number("inflation_dist", inflation_dist, "m", Range::Closed(0.0, 100.0),
              "band inflation distance; >= min_obstacle_dist")
      .Number("w_velocity", w_velocity, "", weight, "band weight: velocity limit")
      .Number("w_angular_velocity", w_angular_velocity, "", weight,
              "band weight: angular velocity limit")
      .Number("w_acceleration", w_acceleration, "", weight, "band weight: acceleration limit")
      .Number("w_angular_acceleration", w_angular_acceleration, "", weight,
              "band weight: angular acceleration limit")
      .Number("w_nonholonomic", w_nonholonomic, "", weight, "band weight: non-holonomic kinematics")
      .Number("w_forward", w_forward, "", weight, "band weight: forward drive")
      .Number("w_obstacle", w_obstacle, "", weight, "band weight: minimum obstacle distance")
      .Number("w_inflation", w_inflation, "", weight, "band weight: inflation distance")
      .Number("w_path", w_path, "", weight, "band weight: following the global path")
      .Number("w_time", w_time, "", weight, "band weight: time optimality")
      .Integer("outer_iterations", outer_iterations, Range::Closed(1, 50), "band outer iterations")
      .Integer("inner_iterations", inner_iterations, Range::Closed(1, 100),
               "band solver iterations")
      .Enum("line_search", line_search, {"bisection", "cubic", "none"},
            "band: Ceres' line search along each step: bisection, cubic (Ceres' default, the "
            "band before docs/performance.md) or none")
      .Integer("feasibility_poses", feasibility_poses, Range::Closed(1, 100),
               "band poses checked against the costmap")
      .Number("robot_radius", robot_radius, "m", Range::NonNegative(),
              "the footprint of the feasibility check")
      .DerivedFrom("robot.radius");
}

void ElasticBandOptions::Validate() const {
  const std::string o = "elastic band options";
  ValidateDeclared(*this, o);
  RequireRange(o, "dt_hysteresis", dt_hysteresis, 0.0, dt_ref * 0.999);
  RequireIntRange(o, "max_poses", max_poses, min_poses, 500);
  RequireRange(o, "inflation_dist", inflation_dist, min_obstacle_dist, 100.0);
}

struct ElasticBand::Field {
  std::vector<double> data;
  int rows = 0, cols = 0;
  double ox = 0, oy = 0, res = 0.05;
  std::unique_ptr<ceres::Grid2D<double, 1>> grid;
  std::unique_ptr<Obstacle::Interp> interp;
};

ElasticBand::ElasticBand(ElasticBandOptions options)
    : options_(std::move(options)), context_(ceres::Context::Create()) {
  options_.Validate();
}
ElasticBand::~ElasticBand() = default;

void ElasticBand::SetDistanceField(const GridF& distance) {
  auto f = std::make_unique<Field>();
  f->rows = distance.height();
  f->cols = distance.width();
  f->ox = distance.origin().x();
  f->oy = distance.origin().y();
  f->res = distance.resolution();
  f->data.assign(distance.data().begin(), distance.data().end());
  f->grid = std::make_unique<ceres::Grid2D<double, 1>>(f->data.data(), 0, f->rows, 0, f->cols);
  f->interp = std::make_unique<Obstacle::Interp>(*f->grid);
  field_ = std::move(f);
}

double ElasticBand::Distance(const Point2& p) const {
  if (!field_) return HUGE_VAL;
  double d;
  field_->interp->Evaluate((p.y() - field_->oy) / field_->res - 0.5,
                           (p.x() - field_->ox) / field_->res - 0.5, &d);
  return d;
}

namespace {

// Inserts poses where a step is too long and merges where it is too short.
void Resize(BandState& b, const ElasticBandOptions& o) {
  bool changed = true;
  for (int guard = 0; changed && guard < 100; ++guard) {
    changed = false;
    for (size_t i = 0; i < b.dts.size(); ++i) {
      if (b.dts[i] > o.dt_ref + o.dt_hysteresis && static_cast<int>(b.poses.size()) < o.max_poses) {
        const Pose2& a = b.poses[i];
        const Pose2& c = b.poses[i + 1];
        const Pose2 mid{(a.x + c.x) / 2, (a.y + c.y) / 2,
                        NormalizeAngle(a.theta + NormalizeAngle(c.theta - a.theta) / 2)};
        b.poses.insert(b.poses.begin() + i + 1, mid);
        b.dts[i] /= 2;
        b.dts.insert(b.dts.begin() + i, b.dts[i]);
        changed = true;
        break;
      }
      if (b.dts[i]<o.dt_ref - o.dt_hysteresis&& static_cast<int>(b.poses.size())> o.min_poses &&
          i + 1 < b.dts.size()) {
        b.dts[i] += b.dts[i + 1];
        b.dts.erase(b.dts.begin() + i + 1);
        b.poses.erase(b.poses.begin() + i + 1);
        changed = true;
        break;
      }
    }
  }
}

BandState StraightBand(const Pose2& start, const Pose2& goal, const ElasticBandOptions& o) {
  const double dist = std::hypot(goal.x - start.x, goal.y - start.y);
  const int n = std::clamp(static_cast<int>(std::ceil(dist / (o.v_max * o.dt_ref))) + 1,
                           o.min_poses, o.max_poses);
  BandState b;
  const double heading = dist > 1e-6 ? std::atan2(goal.y - start.y, goal.x - start.x) : start.theta;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    double th = heading;
    if (i == 0) th = start.theta;
    if (i == n - 1) th = goal.theta;
    b.poses.push_back({start.x + s * (goal.x - start.x), start.y + s * (goal.y - start.y), th});
  }
  b.dts.assign(n - 1, std::max(dist / (o.v_max * (n - 1)), 0.05));
  return b;
}

}  // namespace

BandResult ElasticBand::Optimize(const Pose2& start, const Pose2& goal,
                                 const std::vector<Point2>& path, bool reset) {
  const ElasticBandOptions& o = options_;
  BandState& b = state_;
  const bool warm = !reset && b.poses.size() >= 3 &&
                    std::hypot(b.poses.back().x - goal.x, b.poses.back().y - goal.y) < 1.0 &&
                    std::hypot(b.poses.front().x - start.x, b.poses.front().y - start.y) < 0.5;
  if (!warm) {
    b = StraightBand(start, goal, o);
  } else {
    // Drop the poses the robot has passed, then pin both ends.
    size_t nearest = 0;
    double best = HUGE_VAL;
    for (size_t i = 0; i + 1 < b.poses.size(); ++i) {
      const double d = std::hypot(b.poses[i].x - start.x, b.poses[i].y - start.y);
      if (d < best) {
        best = d;
        nearest = i;
      }
    }
    const size_t drop = std::min(nearest, b.poses.size() - static_cast<size_t>(o.min_poses));
    b.poses.erase(b.poses.begin(), b.poses.begin() + drop);
    b.dts.erase(b.dts.begin(), b.dts.begin() + drop);
    b.poses.front() = start;
    b.poses.back() = goal;
  }
  double w_obs = o.w_obstacle;
  BandResult result;
  for (int outer = 0; outer < o.outer_iterations; ++outer) {
    Resize(b, o);
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    po.context = context_.get();  // one per band, not one per problem
    ceres::Problem problem(po);
    const size_t n = b.poses.size();
    std::vector<std::array<double, 3>> x(n);
    for (size_t i = 0; i < n; ++i) x[i] = {b.poses[i].x, b.poses[i].y, b.poses[i].theta};
    std::vector<double> dt = b.dts;
    // The terms grouped by the variables they share, with analytic Jacobians (band_terms.h).
    const Velocity velocity{o.v_max, o.w_max, o.w_velocity, o.w_angular_velocity};
    const Kinematics kinematics{o.w_nonholonomic, o.w_forward};
    const Acceleration acceleration{o.a_max, o.alpha_max, o.w_acceleration,
                                    o.w_angular_acceleration};
    for (size_t i = 0; i + 1 < n; ++i) {
      problem.AddResidualBlock(new SegmentCost(velocity, kinematics, TimeStep{o.w_time}), nullptr,
                               x[i].data(), x[i + 1].data(), &dt[i]);
      problem.SetParameterLowerBound(&dt[i], 0, 0.01);
    }
    for (size_t i = 0; i + 2 < n; ++i)
      problem.AddResidualBlock(new AccelerationCost(acceleration), nullptr, x[i].data(),
                               x[i + 1].data(), x[i + 2].data(), &dt[i], &dt[i + 1]);
    for (size_t i = 1; i + 1 < n; ++i) {
      std::optional<Obstacle> obstacle;  // none without a distance field
      std::optional<PathPoint> pull;     // none without a path
      if (field_)
        obstacle = Obstacle{field_->interp.get(), field_->ox,       field_->oy, field_->res,
                            o.min_obstacle_dist,  o.inflation_dist, w_obs,      o.w_inflation};
      if (!path.empty() && o.w_path > 0) {
        const size_t k = NearestIndex(path, Point2(x[i][0], x[i][1]));
        pull = PathPoint{path[k].x(), path[k].y(), o.w_path};
      }
      if (obstacle || pull)
        problem.AddResidualBlock(new PoseCost(obstacle, pull), nullptr, x[i].data());
    }
    problem.SetParameterBlockConstant(x.front().data());
    problem.SetParameterBlockConstant(x.back().data());
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = o.inner_iterations;
    if (o.line_search == "none") so.max_num_line_search_step_size_iterations = 0;
    so.line_search_interpolation_type = o.line_search == "cubic" ? ceres::CUBIC : ceres::BISECTION;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    result.final_cost = summary.final_cost;
    for (size_t i = 0; i < n; ++i) b.poses[i] = {x[i][0], x[i][1], NormalizeAngle(x[i][2])};
    b.dts = dt;
    w_obs *= 2.0;
  }
  // Feasibility: the first poses keep the robot disk off obstacles.
  result.command.feasible = true;
  if (field_)
    for (int i = 1; i < std::min<int>(o.feasibility_poses + 1, b.poses.size()); ++i)
      if (Distance(b.poses[i].position()) < o.robot_radius) result.command.feasible = false;
  // Command from the first segment, saturated to the limits.
  const Pose2& a = b.poses[0];
  const Pose2& c = b.poses[1];
  const double dx = c.x - a.x, dy = c.y - a.y;
  const double dir = dx * std::cos(a.theta) + dy * std::sin(a.theta);
  result.command.v =
      std::clamp((dir >= 0 ? 1.0 : -1.0) * std::hypot(dx, dy) / b.dts[0], -o.v_max, o.v_max);
  result.command.w = std::clamp(NormalizeAngle(c.theta - a.theta) / b.dts[0], -o.w_max, o.w_max);
  result.band = b;
  return result;
}

VelocityCommand ElasticBand::Compute(const Pose2& pose, const Pose2& target,
                                     const std::vector<Point2>& path) {
  return Optimize(pose, target, path).command;
}

}  // namespace imaginav::planning
