#include "planning/elastic_band.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/error.h"
#include "core/options.h"
#include "mapping/costmap.h"
#include "planning/band_terms.h"

namespace imaginav::planning {
namespace {

using namespace band_terms;

// A cost function's residuals and Jacobians (one vector per parameter block) at `params`.
struct Evaluation {
  std::vector<double> r;
  std::vector<std::vector<double>> j;
};

Evaluation Evaluate(const ceres::CostFunction& f, const std::vector<std::vector<double>>& params) {
  std::vector<const double*> ptrs;
  for (const auto& p : params) ptrs.push_back(p.data());
  Evaluation e;
  e.r.assign(static_cast<size_t>(f.num_residuals()), 0.0);
  std::vector<double*> jp;
  for (const int32_t size : f.parameter_block_sizes())
    e.j.emplace_back(static_cast<size_t>(f.num_residuals() * size));
  for (auto& b : e.j) jp.push_back(b.data());
  EXPECT_TRUE(f.Evaluate(ptrs.data(), e.r.data(), jp.data()));
  return e;
}

// Residuals within tol_r and Jacobian entries within tol_j, both relative to 1 + |expected|.
void ExpectClose(const Evaluation& got, const Evaluation& want, double tol_r, double tol_j) {
  ASSERT_EQ(got.r.size(), want.r.size());
  ASSERT_EQ(got.j.size(), want.j.size());
  for (size_t i = 0; i < want.r.size(); ++i)
    EXPECT_NEAR(got.r[i], want.r[i], tol_r * (1 + std::abs(want.r[i]))) << "residual " << i;
  for (size_t b = 0; b < want.j.size(); ++b)
    for (size_t k = 0; k < want.j[b].size(); ++k)
      EXPECT_NEAR(got.j[b][k], want.j[b][k], tol_j * (1 + std::abs(want.j[b][k])))
          << "block " << b << " entry " << k;
}

// Compares the Jacobians of an autodiff cost function with central numeric differences.
template <typename Functor, int kRes, int... kBlocks>
void ExpectJacobiansMatch(Functor* f_auto, Functor* f_num,
                          const std::vector<std::vector<double>>& params) {
  const ceres::AutoDiffCostFunction<Functor, kRes, kBlocks...> a(f_auto);
  const ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kRes, kBlocks...> n(f_num);
  ExpectClose(Evaluate(a, params), Evaluate(n, params), 1e-12, 1e-5);
}

// A distance field with one lethal cell at the centre of a 3 m square around the origin.
struct CentreField {
  static std::vector<double> Distances() {
    Grid8 lethal(60, 60, 0.05, Point2(-1.5, -1.5), 0);
    lethal.at(30, 30) = 1;
    const GridF dist = mapping::DistanceField(lethal);
    return {dist.data().begin(), dist.data().end()};
  }
  CentreField() = default;
  CentreField(const CentreField&) = delete;  // grid and interp point into data
  CentreField& operator=(const CentreField&) = delete;
  std::vector<double> data = Distances();
  ceres::Grid2D<double, 1> grid{data.data(), 0, 60, 0, 60};
  Obstacle::Interp interp{grid};
};

TEST(ElasticBandTerms, AutodiffJacobiansMatchNumericDifferentiation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 20; ++t) {
    std::vector<double> a = {u(rng), u(rng), u(rng)},
                        b = {a[0] + 0.3 + 0.1 * u(rng), a[1] + 0.1 * u(rng), a[2] + 0.8 * u(rng)};
    std::vector<double> c = {b[0] + 0.2, b[1] + 0.1 * u(rng), b[2] + 0.5 * u(rng)};
    std::vector<double> dt1 = {0.2 + 0.1 * std::abs(u(rng))}, dt2 = {0.3 + 0.1 * std::abs(u(rng))};
    ExpectJacobiansMatch<Velocity, 2, 3, 3, 1>(new Velocity{0.22, 0.5, 2, 1},
                                               new Velocity{0.22, 0.5, 2, 1}, {a, b, dt1});
    ExpectJacobiansMatch<Acceleration, 2, 3, 3, 3, 1, 1>(
        new Acceleration{0.1, 0.5, 1, 1}, new Acceleration{0.1, 0.5, 1, 1}, {a, b, c, dt1, dt2});
    ExpectJacobiansMatch<Kinematics, 2, 3, 3>(new Kinematics{1000, 1}, new Kinematics{1000, 1},
                                              {a, b});
    ExpectJacobiansMatch<TimeStep, 1, 1>(new TimeStep{1}, new TimeStep{1}, {dt1});
    ExpectJacobiansMatch<PathPoint, 2, 3>(new PathPoint{0.3, -0.2, 1}, new PathPoint{0.3, -0.2, 1},
                                          {a});
  }
  // The obstacle term through the bicubic distance field.
  const CentreField field;
  const Obstacle::Interp& interp = field.interp;
  for (int t = 0; t < 20; ++t) {
    std::vector<double> p = {0.3 * u(rng), 0.3 * u(rng), 0.0};
    ExpectJacobiansMatch<Obstacle, 2, 3>(
        new Obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1},
        new Obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1}, {p});
  }
}

// Appends the residuals and Jacobian rows of `part` (whose blocks are `blocks` of the whole) to
// the expected whole.
void Append(const ceres::CostFunction& part, const std::vector<std::vector<double>>& params,
            const std::vector<int>& blocks, const std::vector<int>& sizes, Evaluation* whole) {
  std::vector<std::vector<double>> sub;
  for (int b : blocks) sub.push_back(params[static_cast<size_t>(b)]);
  const Evaluation e = Evaluate(part, sub);
  if (whole->j.empty()) whole->j.resize(sizes.size());
  for (int i = 0; i < part.num_residuals(); ++i) {
    whole->r.push_back(e.r[static_cast<size_t>(i)]);
    for (size_t b = 0; b < sizes.size(); ++b) {
      const auto at = std::find(blocks.begin(), blocks.end(), static_cast<int>(b));
      for (int c = 0; c < sizes[b]; ++c)
        whole->j[b].push_back(at == blocks.end() ? 0.0
                                                 : e.j[static_cast<size_t>(at - blocks.begin())]
                                                      [static_cast<size_t>(i * sizes[b] + c)]);
    }
  }
}

// The band solves with grouped cost functions whose Jacobians are written out by hand; they
// must equal the terms' autodiff, including where the hinges are active (fast, turning, braking,
// reversing poses and poses inside the obstacle distance) and where they are not.
TEST(ElasticBandTerms, AnalyticCostsEqualTheTermsAutodiff) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Velocity velocity{0.22, 0.5, 50, 10};
  const Kinematics kinematics{1000, 100};
  const TimeStep time{1.0};
  const Acceleration acceleration{0.1, 0.5, 1, 1};
  for (int t = 0; t < 200; ++t) {
    const double step = t % 2 ? 0.05 : 0.4;  // slow and fast segments
    std::vector<double> a = {u(rng), u(rng), 3.0 * u(rng)},
                        b = {a[0] + step * u(rng), a[1] + step * u(rng), a[2] + 1.5 * u(rng)},
                        c = {b[0] + step * u(rng), b[1] + step * u(rng), b[2] + 1.5 * u(rng)};
    std::vector<double> dt1 = {0.1 + 0.3 * std::abs(u(rng))}, dt2 = {0.1 + 0.3 * std::abs(u(rng))};
    using V = ceres::AutoDiffCostFunction<Velocity, 2, 3, 3, 1>;
    using K = ceres::AutoDiffCostFunction<Kinematics, 2, 3, 3>;
    using T = ceres::AutoDiffCostFunction<TimeStep, 1, 1>;
    Evaluation segment;
    Append(V(new Velocity(velocity)), {a, b, dt1}, {0, 1, 2}, {3, 3, 1}, &segment);
    Append(K(new Kinematics(kinematics)), {a, b, dt1}, {0, 1}, {3, 3, 1}, &segment);
    Append(T(new TimeStep(time)), {a, b, dt1}, {2}, {3, 3, 1}, &segment);
    ExpectClose(Evaluate(SegmentCost(velocity, kinematics, time), {a, b, dt1}), segment, 1e-12,
                1e-9);
    using A = ceres::AutoDiffCostFunction<Acceleration, 2, 3, 3, 3, 1, 1>;
    Evaluation accel;
    Append(A(new Acceleration(acceleration)), {a, b, c, dt1, dt2}, {0, 1, 2, 3, 4}, {3, 3, 3, 1, 1},
           &accel);
    ExpectClose(Evaluate(AccelerationCost(acceleration), {a, b, c, dt1, dt2}), accel, 1e-12, 1e-9);
  }
  const CentreField field;
  const Obstacle::Interp& interp = field.interp;
  const Obstacle obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1};
  const PathPoint pull{0.3, -0.2, 1};
  for (int t = 0; t < 50; ++t) {
    const std::vector<double> p = {0.5 * u(rng), 0.5 * u(rng), u(rng)};
    Evaluation pose;
    Append(ceres::AutoDiffCostFunction<Obstacle, 2, 3>(new Obstacle(obstacle)), {p}, {0}, {3},
           &pose);
    Append(ceres::AutoDiffCostFunction<PathPoint, 2, 3>(new PathPoint(pull)), {p}, {0}, {3}, &pose);
    ExpectClose(Evaluate(PoseCost(obstacle, pull), {p}), pose, 1e-12, 1e-9);
    // Without a path point, its two residuals and their Jacobian rows are zero.
    Evaluation obstacle_only = pose;
    std::fill(obstacle_only.r.begin() + 2, obstacle_only.r.end(), 0.0);
    std::fill(obstacle_only.j[0].begin() + 6, obstacle_only.j[0].end(), 0.0);
    ExpectClose(Evaluate(PoseCost(obstacle, std::nullopt), {p}), obstacle_only, 1e-12, 1e-9);
  }
}

GridF FieldWith(const std::vector<Point2>& obstacles) {
  Grid8 lethal(80, 60, 0.05, Point2(-1.0, -1.5), 0);
  for (const auto& o : obstacles) {
    const auto c = lethal.WorldToCell(o);
    lethal.at(c.x(), c.y()) = 1;
  }
  return mapping::DistanceField(lethal);
}

TEST(ElasticBand, StraightFreeCorridorGivesStraightBandAtMaxVelocity) {
  ElasticBand band;
  band.SetDistanceField(FieldWith({{2.9, 1.4}}));  // far away
  std::vector<Point2> path;
  for (int i = 0; i <= 40; ++i) path.emplace_back(0.05 * i, 0.0);
  const BandResult r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, path);
  ASSERT_TRUE(r.command.feasible);
  double total_t = 0;
  for (size_t i = 0; i < r.band.poses.size(); ++i) {
    EXPECT_NEAR(r.band.poses[i].y, 0.0, 1e-3);
    EXPECT_NEAR(r.band.poses[i].theta, 0.0, 1e-2);
  }
  for (double dt : r.band.dts) total_t += dt;
  EXPECT_NEAR(2.0 / total_t, 0.22, 0.02);  // average speed close to v_max
  EXPECT_NEAR(r.command.v, 0.22, 0.02);
  EXPECT_NEAR(r.command.w, 0.0, 0.05);
}

TEST(ElasticBand, KeepsMinObstacleDistanceAndVelocityLimits) {
  ElasticBandOptions o;
  ElasticBand band(o);
  const Point2 obstacle(1.025, 0.025);  // the centre of the lethal cell the field measures from
  band.SetDistanceField(FieldWith({obstacle}));
  std::vector<Point2> path = {{0, 0}, {2.0, 0}};
  BandResult r;
  for (int i = 0; i < 3; ++i) r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, path);  // warm starts
  for (size_t i = 1; i + 1 < r.band.poses.size(); ++i)
    EXPECT_GE((r.band.poses[i].position() - obstacle).norm(), o.min_obstacle_dist - 0.02) << i;
  for (size_t i = 0; i + 1 < r.band.poses.size(); ++i) {
    const double v =
        (r.band.poses[i + 1].position() - r.band.poses[i].position()).norm() / r.band.dts[i];
    EXPECT_LE(v, o.v_max * 1.05) << i;
  }
  EXPECT_TRUE(r.command.feasible);
}

// The line search is one of Ceres' and named in the error otherwise; each choice keeps the band
// off the obstacle crossing its straight line, except "none", which stalls there (its option
// text says so).
TEST(ElasticBand, LineSearchChoicesAreValidatedAndBehaveAsDocumented) {
  ElasticBandOptions bad;
  OptionTable table;
  bad.Declare(table);
  for (const OptionField& f : table.fields())
    if (f.name == "line_search") {
      EXPECT_FALSE(f.SetName("golden"));  // an unknown name sets nothing
      EXPECT_EQ(f.Value(), "bisection");
      EXPECT_TRUE(f.SetName("cubic"));
      EXPECT_EQ(bad.line_search, LineSearch::kCubic);
    }
  EXPECT_EQ(bad.line_search, LineSearch::kCubic);
  const Point2 obstacle(1.025, 0.025);
  for (const LineSearch choice : {LineSearch::kBisection, LineSearch::kCubic, LineSearch::kNone}) {
    ElasticBandOptions o;
    o.line_search = choice;
    ElasticBand band(o);
    band.SetDistanceField(FieldWith({obstacle}));
    BandResult r;
    for (int i = 0; i < 3; ++i) r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, {{0, 0}, {2.0, 0}});
    double closest = HUGE_VAL;
    for (size_t i = 1; i + 1 < r.band.poses.size(); ++i)
      closest = std::min(closest, (r.band.poses[i].position() - obstacle).norm());
    if (choice == LineSearch::kNone)
      EXPECT_LT(closest, o.min_obstacle_dist - 0.02) << static_cast<int>(choice);
    else
      EXPECT_GE(closest, o.min_obstacle_dist - 0.02) << static_cast<int>(choice);
  }
}

// Rotation is part of the band: toward a goal behind the robot the band begins by turning on
// the spot within w_max, and driving its commands reaches the goal without a reversing or an
// infeasible command (the supervisor's recovery triggers).
TEST(ElasticBand, AGoalBehindIsReachedByTurningWithinTheLimits) {
  ElasticBandOptions o;
  o.turn_in_place = true;
  ElasticBand band(o);
  band.SetDistanceField(FieldWith({{2.9, 1.4}}));  // far away
  Pose2 pose{1.5, 0.0, 0.0};
  const Pose2 goal{0.0, 0.0, M_PI};
  std::vector<Point2> path;
  for (int i = 0; i <= 30; ++i) path.emplace_back(1.5 - 0.05 * i, 0.0);
  const BandResult first = band.Optimize(pose, goal, path);
  EXPECT_EQ(first.command.v, 0.0);  // turns first
  EXPECT_GT(std::abs(first.command.w), 0.5);
  EXPECT_LE(std::abs(first.command.w), o.w_max);
  int cycles = 0;
  for (; cycles < 200 && std::hypot(pose.x - goal.x, pose.y - goal.y) > 0.1; ++cycles) {
    const VelocityCommand c = band.Compute(pose, goal, path);
    ASSERT_TRUE(c.feasible) << cycles;
    ASSERT_GE(c.v, 0.0) << cycles;  // never reverses
    ASSERT_LE(std::abs(c.w), o.w_max + 1e-9) << cycles;
    pose.theta = NormalizeAngle(pose.theta + c.w * 0.1);
    pose.x += c.v * 0.1 * std::cos(pose.theta);
    pose.y += c.v * 0.1 * std::sin(pose.theta);
  }
  EXPECT_LT(cycles, 200) << "the goal behind was not reached";
  // A stretch of poses at one place that winds a full turn is unwound to the direct rotation.
  BandState wound;
  for (int k = 0; k <= 8; ++k) wound.poses.push_back({0.0, 0.0, NormalizeAngle(-0.8 * k)});
  wound.poses.push_back({0.5, 0.0, 0.0});
  wound.dts.assign(wound.poses.size() - 1, 0.3);
  // -0.8 * 8 = -6.4 rad wound, against a direct rotation of -6.4 + 2 pi = -0.117 rad.
  EXPECT_TRUE(UnwindBand(wound));
  double total = 0.0;
  for (size_t k = 0; k + 1 < 9; ++k)
    total += NormalizeAngle(wound.poses[k + 1].theta - wound.poses[k].theta);
  EXPECT_NEAR(total, NormalizeAngle(-6.4), 1e-9);
  EXPECT_FALSE(UnwindBand(wound));  // nothing left to unwind
}

// Homotopy classes: two polylines around an obstacle point, one on each side, differ; two on
// the same side do not. With two candidates the band keeps an alternative around an obstacle
// on its way in the other class, both clear of it.
TEST(ElasticBand, TwoCandidateBandsAroundAnObstacleAreInDifferentHomotopyClasses) {
  const std::vector<Point2> obstacle = {{1.0, 0.0}};
  const std::vector<Pose2> above = {{0, 0, 0}, {1.0, 0.5, 0}, {2.0, 0, 0}};
  const std::vector<Pose2> above2 = {{0, 0, 0}, {1.0, 0.8, 0}, {2.0, 0, 0}};
  const std::vector<Pose2> below = {{0, 0, 0}, {1.0, -0.5, 0}, {2.0, 0, 0}};
  EXPECT_FALSE(SameHomotopyClass(above, below, obstacle));
  EXPECT_TRUE(SameHomotopyClass(above, above2, obstacle));
  EXPECT_TRUE(SameHomotopyClass(above, below, {{5.0, 5.0}}));  // no obstacle between them

  ElasticBandOptions o;
  o.candidates = 2;
  ElasticBand band(o);
  // A 0.3 m block centred on the chord at (1, 0.05); the global path passes above it.
  std::vector<Point2> cells;
  for (double x = 0.875; x < 1.15; x += 0.05)
    for (double y = -0.075; y < 0.2; y += 0.05) cells.emplace_back(x, y);
  band.SetDistanceField(FieldWith(cells));
  std::vector<Point2> path;
  for (int i = 0; i <= 20; ++i) {
    const double x = 0.1 * i;
    path.emplace_back(x, 0.55 * std::sin(M_PI * x / 2.0));
  }
  BandResult r;
  for (int k = 0; k < 5; ++k) r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, path);
  EXPECT_EQ(r.candidates, 2);
  ASSERT_EQ(band.alternatives().size(), 1u);
  const BandState& alt = band.alternatives()[0];
  ASSERT_FALSE(alt.poses.empty());
  EXPECT_FALSE(SameHomotopyClass(band.LocalPlan(), alt.poses, {{1.0, 0.05}}));
  for (const std::vector<Pose2>* b :
       std::vector<const std::vector<Pose2>*>{&alt.poses, &r.band.poses})
    for (size_t i = 1; i + 1 < b->size(); ++i)
      EXPECT_GE(band.Distance((*b)[i].position()), o.min_obstacle_dist - 0.03)
          << i << " " << (b == &alt.poses) << " " << (*b)[i].x << "," << (*b)[i].y;
  // One candidate keeps no alternative.
  ElasticBand single;
  single.SetDistanceField(FieldWith(cells));
  EXPECT_EQ(single.Optimize({0, 0, 0}, {2.0, 0, 0}, path).candidates, 1);
  EXPECT_TRUE(single.alternatives().empty());
}

// The band weighs the graded cost it is given (band.w_graded): a costly but crossable blob on
// the straight line pushes the band aside, where without the weight it stays straight.
TEST(ElasticBand, TheGradedCostPushesTheBandAside) {
  GridF cost(80, 60, 0.05, Point2(-1.0, -1.5), 0.f);
  for (int iy = 0; iy < 60; ++iy)
    for (int ix = 0; ix < 80; ++ix) {
      const Point2 c = cost.CellCenter(ix, iy);
      const double d = (c - Point2(1.0, -0.05)).norm();
      cost.at(ix, iy) = static_cast<float>(std::max(0.0, 0.8 * (1.0 - d / 0.5)));
    }
  std::vector<Point2> path;
  for (int i = 0; i <= 40; ++i) path.emplace_back(0.05 * i, 0.0);
  auto widest = [&](double w) {
    ElasticBandOptions o;
    o.w_graded = w;
    ElasticBand band(o);
    band.SetDistanceField(FieldWith({{2.9, 1.4}}));  // far away
    band.SetGradedCost(cost);
    BandResult r;
    for (int k = 0; k < 5; ++k) r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, path);
    double y = 0.0;
    for (const Pose2& p : r.band.poses) y = std::max(y, std::abs(p.y));
    return y;
  };
  EXPECT_LT(widest(0.0), 0.01);
  EXPECT_GT(widest(2.0), 0.05);
}

}  // namespace
}  // namespace imaginav::planning
