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
      .Number("w_graded", w_graded, "", weight,
              "band weight: the graded cost of the local window (imagination_cost: graded)")
      .Integer("outer_iterations", outer_iterations, Range::Closed(1, 50), "band outer iterations")
      .Integer("inner_iterations", inner_iterations, Range::Closed(1, 100),
               "band solver iterations")
      .Enum("line_search", line_search, {"bisection", "cubic", "none"},
            "band: Ceres' line search along each step: bisection, cubic (Ceres' default, the "
            "band before docs/performance.md) or none")
      .Bool("turn_in_place", turn_in_place,
            "band: rotation is part of the band (turns on the spot toward a goal behind, "
            "unwinds full turns; TEB's orientation handling)")
      .Integer("candidates", candidates, Range::Closed(1, 4),
               "band: candidate bands in distinct homotopy classes (1: the band along the path "
               "only)")
      .Number("switch_ratio", switch_ratio, "", Range::Closed(0.01, 1.0),
              "band: an alternative candidate is driven below this ratio of the driven band's "
              "cost")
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
    : options_(options), context_(ceres::Context::Create()) {
  options_.Validate();
}
ElasticBand::~ElasticBand() = default;

std::unique_ptr<ElasticBand::Field> ElasticBand::MakeField(const GridF& grid) {
  auto f = std::make_unique<Field>();
  f->rows = grid.height();
  f->cols = grid.width();
  f->ox = grid.origin().x();
  f->oy = grid.origin().y();
  f->res = grid.resolution();
  f->data.assign(grid.data().begin(), grid.data().end());
  f->grid = std::make_unique<ceres::Grid2D<double, 1>>(f->data.data(), 0, f->rows, 0, f->cols);
  f->interp = std::make_unique<Obstacle::Interp>(*f->grid);
  return f;
}

void ElasticBand::SetDistanceField(const GridF& distance) { field_ = MakeField(distance); }

void ElasticBand::SetGradedCost(const GridF& cost) {
  if (options_.w_graded <= 0.0) return;
  const bool any =
      std::any_of(cost.data().begin(), cost.data().end(), [](float v) { return v > 0.f; });
  if (any)
    graded_ = MakeField(cost);
  else
    graded_.reset();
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

// The headings of a polyline's poses: each toward the next point (the last one's is kept).
void HeadAlong(BandState& b) {
  for (size_t i = 1; i + 1 < b.poses.size(); ++i) {
    const double dx = b.poses[i + 1].x - b.poses[i].x, dy = b.poses[i + 1].y - b.poses[i].y;
    if (std::hypot(dx, dy) > 1e-6) b.poses[i].theta = std::atan2(dy, dx);
  }
}

// Poses from `start` to `goal` through `via` (none when empty), about one v_max * dt_ref apart;
// with `turn` a goal direction more than 45 degrees off the start heading is first turned to on
// the spot, within w_max.
BandState PolylineBand(const Pose2& start, const std::vector<Point2>& via, const Pose2& goal,
                       const ElasticBandOptions& o, bool turn) {
  std::vector<Point2> corners{start.position()};
  corners.insert(corners.end(), via.begin(), via.end());
  corners.push_back(goal.position());
  double dist = 0.0;
  for (size_t i = 1; i < corners.size(); ++i) dist += (corners[i] - corners[i - 1]).norm();
  BandState b;
  b.poses.push_back(start);
  const Point2 first = corners.size() > 2 ? corners[1] : goal.position();
  const double heading = (first - start.position()).norm() > 1e-6
                             ? std::atan2(first.y() - start.y, first.x() - start.x)
                             : start.theta;
  const double err = NormalizeAngle(heading - start.theta);
  int spin = 0;
  if (turn && std::abs(err) > M_PI / 4) {
    spin = static_cast<int>(std::ceil(std::abs(err) / (0.8 * o.w_max * o.dt_ref)));
    spin = std::min(spin, std::max(0, o.max_poses - o.min_poses));
    for (int k = 1; k <= spin; ++k)
      b.poses.push_back({start.x, start.y, NormalizeAngle(start.theta + err * k / spin)});
  }
  const int room = std::max(o.min_poses - 1 - spin, 2);
  const int n = std::clamp(static_cast<int>(std::ceil(dist / (o.v_max * o.dt_ref))) + 1, room,
                           std::max(room, o.max_poses - spin));
  size_t leg = 1;
  double leg_start = 0.0;
  for (int i = 1; i < n; ++i) {
    const double s = dist * i / (n - 1);
    while (leg + 1 < corners.size() && leg_start + (corners[leg] - corners[leg - 1]).norm() < s) {
      leg_start += (corners[leg] - corners[leg - 1]).norm();
      ++leg;
    }
    const double len = (corners[leg] - corners[leg - 1]).norm();
    const double f = len > 1e-9 ? std::clamp((s - leg_start) / len, 0.0, 1.0) : 1.0;
    const Point2 p = corners[leg - 1] + f * (corners[leg] - corners[leg - 1]);
    b.poses.push_back({p.x(), p.y(), heading});
  }
  if (b.poses.size() < 2) b.poses.push_back(goal);
  b.poses.back() = goal;
  HeadAlong(b);
  if (spin > 0) b.poses[static_cast<size_t>(spin)].theta = heading;
  const size_t segments = b.poses.size() - 1;
  const double drive_dt = std::max(dist / (o.v_max * std::max<double>(1, segments - spin)), 0.05);
  b.dts.assign(segments, drive_dt);
  for (int k = 0; k < spin; ++k)
    b.dts[static_cast<size_t>(k)] = std::max(std::abs(err) / spin / (0.8 * o.w_max), 0.05);
  return b;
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

bool SameHomotopyClass(const std::vector<Pose2>& a, const std::vector<Pose2>& b,
                       const std::vector<Point2>& obstacles) {
  std::vector<Point2> loop;
  loop.reserve(a.size() + b.size());
  for (const Pose2& p : a) loop.push_back(p.position());
  for (auto it = b.rbegin(); it != b.rend(); ++it) loop.push_back(it->position());
  if (loop.size() < 3) return true;
  for (const Point2& q : obstacles) {
    // The winding number of the loop around q (crossings of the ray to +x, signed).
    int winding = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
      const Point2& p0 = loop[i];
      const Point2& p1 = loop[(i + 1) % loop.size()];
      const double cross =
          (p1.x() - p0.x()) * (q.y() - p0.y()) - (q.x() - p0.x()) * (p1.y() - p0.y());
      if (p0.y() <= q.y()) {
        if (p1.y() > q.y() && cross > 0) ++winding;
      } else if (p1.y() <= q.y() && cross < 0) {
        --winding;
      }
    }
    if (winding != 0) return false;
  }
  return true;
}

bool UnwindBand(BandState& band) {
  auto& p = band.poses;
  bool unwound = false;
  size_t i = 0;
  while (i + 1 < p.size()) {
    size_t j = i;
    double wound = 0.0;
    while (j + 1 < p.size() && std::hypot(p[j + 1].x - p[j].x, p[j + 1].y - p[j].y) < 0.01) {
      wound += NormalizeAngle(p[j + 1].theta - p[j].theta);
      ++j;
    }
    if (j > i + 1) {
      const double direct = NormalizeAngle(p[j].theta - p[i].theta);
      if (std::abs(wound - direct) > M_PI) {
        for (size_t k = i + 1; k < j; ++k)
          p[k].theta = NormalizeAngle(p[i].theta + direct * static_cast<double>(k - i) /
                                                       static_cast<double>(j - i));
        unwound = true;
      }
    }
    i = std::max(j, i + 1);
  }
  return unwound;
}

bool ElasticBand::Prepare(BandState& b, const Pose2& start, const Pose2& goal, bool reset) const {
  const ElasticBandOptions& o = options_;
  const bool warm = !reset && b.poses.size() >= 3 &&
                    std::hypot(b.poses.back().x - goal.x, b.poses.back().y - goal.y) < 1.0 &&
                    std::hypot(b.poses.front().x - start.x, b.poses.front().y - start.y) < 0.5;
  if (!warm) {
    b = o.turn_in_place ? PolylineBand(start, {}, goal, o, true) : StraightBand(start, goal, o);
    return false;
  }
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
  if (o.turn_in_place) UnwindBand(b);
  return true;
}

// TEB's steps, each its own function: the graph of a band's terms (BuildGraph), one solve of it
// (OptimizeGraph), the outer iterations with the obstacle weight doubled each time (Solve), the
// feasibility check (IsFeasible) and the command of the first segment (FirstCommand).
void ElasticBand::BuildGraph(ceres::Problem& problem, std::vector<std::array<double, 3>>& x,
                             std::vector<double>& dt, const std::vector<Point2>& path,
                             double w_obs) const {
  const ElasticBandOptions& o = options_;
  const size_t n = x.size();
  // The terms grouped by the variables they share, with analytic Jacobians (band_terms.h).
  const Velocity velocity{o.v_max, o.w_max, o.w_velocity, o.w_angular_velocity};
  const Kinematics kinematics{o.w_nonholonomic, o.w_forward};
  const Acceleration acceleration{o.a_max, o.alpha_max, o.w_acceleration, o.w_angular_acceleration};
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
    if (graded_)
      problem.AddResidualBlock(
          new GradedCost(graded_->interp.get(), graded_->ox, graded_->oy, graded_->res, o.w_graded),
          nullptr, x[i].data());
  }
  problem.SetParameterBlockConstant(x.front().data());
  problem.SetParameterBlockConstant(x.back().data());
}

double ElasticBand::OptimizeGraph(BandState& b, const std::vector<Point2>& path,
                                  double w_obs) const {
  const ElasticBandOptions& o = options_;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.context = context_.get();  // one per band, not one per problem
  ceres::Problem problem(po);
  const size_t n = b.poses.size();
  std::vector<std::array<double, 3>> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = {b.poses[i].x, b.poses[i].y, b.poses[i].theta};
  std::vector<double> dt = b.dts;
  BuildGraph(problem, x, dt, path, w_obs);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.inner_iterations;
  if (o.line_search == LineSearch::kNone) so.max_num_line_search_step_size_iterations = 0;
  so.line_search_interpolation_type =
      o.line_search == LineSearch::kCubic ? ceres::CUBIC : ceres::BISECTION;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  for (size_t i = 0; i < n; ++i) b.poses[i] = {x[i][0], x[i][1], NormalizeAngle(x[i][2])};
  b.dts = dt;
  return summary.final_cost;
}

bool ElasticBand::IsFeasible(const BandState& b) const {
  if (!field_) return true;
  // The first poses keep the robot disk off obstacles.
  for (int i = 1; i < std::min<int>(options_.feasibility_poses + 1, b.poses.size()); ++i)
    if (Distance(b.poses[i].position()) < options_.robot_radius) return false;
  return true;
}

VelocityCommand ElasticBand::FirstCommand(const BandState& b) const {
  const ElasticBandOptions& o = options_;
  // From the first segment, saturated to the limits.
  VelocityCommand command;
  const Pose2& a = b.poses[0];
  const Pose2& c = b.poses[1];
  const double dx = c.x - a.x, dy = c.y - a.y;
  const double dir = dx * std::cos(a.theta) + dy * std::sin(a.theta);
  command.v =
      std::clamp((dir >= 0 ? 1.0 : -1.0) * std::hypot(dx, dy) / b.dts[0], -o.v_max, o.v_max);
  command.w = std::clamp(NormalizeAngle(c.theta - a.theta) / b.dts[0], -o.w_max, o.w_max);
  if (o.turn_in_place && dir < 0 && o.w_forward > 0) {
    // The band turns before it drives: a first segment that points backwards is a turn on the
    // spot toward the band's heading ahead, for a robot that cannot reverse.
    command.v = 0.0;
    double ahead = c.theta;
    for (size_t k = 1; k < b.poses.size(); ++k)
      if (std::hypot(b.poses[k].x - a.x, b.poses[k].y - a.y) > 0.05) {
        ahead = std::atan2(b.poses[k].y - a.y, b.poses[k].x - a.x);
        break;
      }
    command.w = std::clamp(NormalizeAngle(ahead - a.theta) / std::max(b.dts[0], o.dt_ref), -o.w_max,
                           o.w_max);
  }
  return command;
}

BandResult ElasticBand::Solve(BandState& b, const std::vector<Point2>& path) {
  const ElasticBandOptions& o = options_;
  double w_obs = o.w_obstacle;
  BandResult result;
  for (int outer = 0; outer < o.outer_iterations; ++outer) {
    Resize(b, o);
    result.final_cost = OptimizeGraph(b, path, w_obs);
    w_obs *= 2.0;
  }
  if (o.turn_in_place) UnwindBand(b);
  const bool feasible = IsFeasible(b);
  result.command = FirstCommand(b);
  result.command.feasible = feasible;
  result.band = b;
  return result;
}

std::vector<Point2> ElasticBand::ObstaclePoints() const {
  std::vector<Point2> points;
  if (!field_) return points;
  // Every second cell of the obstacles (distance 0) of the local window.
  for (int r = 0; r < field_->rows; r += 2)
    for (int c = 0; c < field_->cols; c += 2)
      if (field_->data[static_cast<size_t>(r) * field_->cols + c] <= 0.0)
        points.emplace_back(field_->ox + (c + 0.5) * field_->res,
                            field_->oy + (r + 0.5) * field_->res);
  return points;
}

double ElasticBand::RankCost(const BandState& b) const {
  double t = 0.0;
  for (double dt : b.dts) t += dt;
  double violation = 0.0;
  if (field_)
    for (size_t i = 1; i + 1 < b.poses.size(); ++i)
      violation += std::max(0.0, options_.min_obstacle_dist - Distance(b.poses[i].position()));
  return t + 100.0 * violation;
}

BandState ElasticBand::Alternative(const Pose2& start, const Pose2& goal,
                                   const std::vector<Point2>& obstacles,
                                   std::vector<Point2>* guide) const {
  const ElasticBandOptions& o = options_;
  if (!field_ || state_.poses.size() < 3) return {};
  const Point2 s = start.position(), g = goal.position();
  const Point2 chord = g - s;
  const double len = chord.norm();
  if (len < 0.3) return {};
  const Point2 normal(-chord.y() / len, chord.x() / len);
  // The obstacle nearest the chord's middle part, and the side of it the driven band takes.
  double best = HUGE_VAL;
  Point2 obstacle = Point2::Zero();
  for (const Point2& q : obstacles) {
    const double along = (q - s).dot(chord) / (len * len);
    if (along < 0.1 || along > 0.9) continue;
    const double across = std::abs((q - s).dot(normal));
    if (across < best) {
      best = across;
      obstacle = q;
    }
  }
  if (best > 1.0) return {};
  const Pose2& mid = state_.poses[state_.poses.size() / 2];
  const double driven_side = (mid.position() - obstacle).dot(normal);
  const double side = driven_side >= 0 ? -1.0 : 1.0;
  for (double off = o.inflation_dist + o.robot_radius; off <= 1.5; off += 0.1) {
    const Point2 via = obstacle + side * off * normal;
    if (Distance(via) < o.inflation_dist) continue;
    guide->clear();
    for (const auto& [a, b] : {std::pair{s, via}, std::pair{via, g}}) {
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
      for (int k = 0; k < n; ++k) guide->push_back(a + (b - a) * (static_cast<double>(k) / n));
    }
    guide->push_back(g);
    return PolylineBand(start, {via}, goal, o, o.turn_in_place);
  }
  return {};
}

BandResult ElasticBand::Optimize(const Pose2& start, const Pose2& goal,
                                 const std::vector<Point2>& path, bool reset) {
  const ElasticBandOptions& o = options_;
  Prepare(state_, start, goal, reset);
  if (reset) alternatives_.clear();
  BandResult result = Solve(state_, path);
  if (o.candidates <= 1) return result;
  // The alternatives: warm-started, or started anew through a via point; one that fell into the
  // driven band's class (or another's) is dropped and started anew next cycle.
  const std::vector<Point2> obstacles = ObstaclePoints();
  alternatives_.resize(static_cast<size_t>(o.candidates - 1));
  guides_.resize(alternatives_.size());
  double driven_cost = result.command.feasible ? RankCost(state_) : HUGE_VAL;
  int chosen = 0;
  BandResult chosen_result;
  for (size_t k = 0; k < alternatives_.size(); ++k) {
    BandState& alt = alternatives_[k];
    if (alt.poses.empty() || !Prepare(alt, start, goal, false))
      alt = Alternative(start, goal, obstacles, &guides_[k]);
    if (alt.poses.empty()) continue;
    ++result.candidates;
    BandResult r = Solve(alt, guides_[k]);
    bool distinct = !SameHomotopyClass(alt.poses, state_.poses, obstacles);
    for (size_t m = 0; m < k && distinct; ++m)
      if (!alternatives_[m].poses.empty())
        distinct = !SameHomotopyClass(alt.poses, alternatives_[m].poses, obstacles);
    if (!distinct) {
      alt = {};
      continue;
    }
    const double cost = r.command.feasible ? RankCost(alt) : HUGE_VAL;
    if (cost < o.switch_ratio * driven_cost) {
      driven_cost = cost;
      chosen = static_cast<int>(k) + 1;
      chosen_result = std::move(r);
    }
  }
  if (chosen == 0) return result;
  // Drive the alternative: it becomes the band; the band it replaces is dropped, and the slot
  // starts an alternative anew next cycle.
  const size_t slot = static_cast<size_t>(chosen - 1);
  state_ = std::move(alternatives_[slot]);
  alternatives_[slot] = {};
  guides_[slot].clear();
  chosen_result.candidates = result.candidates;
  chosen_result.chosen = chosen;
  return chosen_result;
}

VelocityCommand ElasticBand::Compute(const Pose2& pose, const Pose2& target,
                                     const std::vector<Point2>& path) {
  return Optimize(pose, target, path).command;
}

}  // namespace imaginav::planning
