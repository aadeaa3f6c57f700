#include "planning/elastic_band.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/error.h"
#include "mapping/costmap.h"
#include "planning/band_terms.h"

namespace imaginav::planning {
namespace {

using namespace band_terms;

// Compares the Jacobians of an autodiff cost function with central numeric differences.
template <typename Functor, int kRes, int... kBlocks>
void ExpectJacobiansMatch(Functor* f_auto, Functor* f_num,
                          std::vector<std::vector<double>> params) {
  ceres::AutoDiffCostFunction<Functor, kRes, kBlocks...> a(f_auto);
  ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, kRes, kBlocks...> n(f_num);
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  const int sizes[] = {kBlocks...};
  std::vector<std::vector<double>> ja, jn;
  std::vector<double*> pa, pn;
  for (int s : sizes) {
    ja.emplace_back(kRes * s);
    jn.emplace_back(kRes * s);
  }
  for (size_t i = 0; i < ja.size(); ++i) {
    pa.push_back(ja[i].data());
    pn.push_back(jn[i].data());
  }
  double ra[kRes], rn[kRes];
  ASSERT_TRUE(a.Evaluate(ptrs.data(), ra, pa.data()));
  ASSERT_TRUE(n.Evaluate(ptrs.data(), rn, pn.data()));
  for (int r = 0; r < kRes; ++r) EXPECT_NEAR(ra[r], rn[r], 1e-12);
  for (size_t b = 0; b < ja.size(); ++b)
    for (size_t k = 0; k < ja[b].size(); ++k)
      EXPECT_NEAR(ja[b][k], jn[b][k], 1e-5 * (1 + std::abs(ja[b][k])))
          << "block " << b << " entry " << k;
}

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
  Grid8 lethal(60, 60, 0.05, Point2(-1.5, -1.5), 0);
  lethal.at(30, 30) = 1;
  const GridF dist = mapping::DistanceField(lethal);
  std::vector<double> data(dist.data().begin(), dist.data().end());
  ceres::Grid2D<double, 1> grid(data.data(), 0, 60, 0, 60);
  const Obstacle::Interp interp(grid);
  for (int t = 0; t < 20; ++t) {
    std::vector<double> p = {0.3 * u(rng), 0.3 * u(rng), 0.0};
    ExpectJacobiansMatch<Obstacle, 2, 3>(
        new Obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1},
        new Obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1}, {p});
  }
}

// Evaluates a cost function's residuals and Jacobians (one vector per parameter block).
void EvaluateCost(const ceres::CostFunction& f, const std::vector<std::vector<double>>& params,
                  std::vector<double>* r, std::vector<std::vector<double>>* j) {
  std::vector<const double*> ptrs;
  for (const auto& p : params) ptrs.push_back(p.data());
  r->assign(f.num_residuals(), 0.0);
  j->clear();
  std::vector<double*> jp;
  for (const int32_t size : f.parameter_block_sizes()) j->emplace_back(f.num_residuals() * size);
  for (auto& b : *j) jp.push_back(b.data());
  ASSERT_TRUE(f.Evaluate(ptrs.data(), r->data(), jp.data()));
}

// Appends the residuals and Jacobian rows of `part` (whose blocks are `blocks` of the whole) to
// the expected whole.
void Append(const ceres::CostFunction& part, const std::vector<std::vector<double>>& params,
            const std::vector<int>& blocks, const std::vector<int>& sizes, std::vector<double>* r,
            std::vector<std::vector<double>>* j) {
  std::vector<double> pr;
  std::vector<std::vector<double>> pj;
  std::vector<std::vector<double>> sub;
  for (int b : blocks) sub.push_back(params[static_cast<size_t>(b)]);
  EvaluateCost(part, sub, &pr, &pj);
  const int rows = part.num_residuals();
  if (j->empty()) j->resize(sizes.size());
  for (int i = 0; i < rows; ++i) {
    r->push_back(pr[static_cast<size_t>(i)]);
    for (size_t b = 0; b < sizes.size(); ++b) {
      const auto at = std::find(blocks.begin(), blocks.end(), static_cast<int>(b));
      for (int c = 0; c < sizes[b]; ++c)
        (*j)[b].push_back(at == blocks.end() ? 0.0
                                             : pj[static_cast<size_t>(at - blocks.begin())]
                                                 [static_cast<size_t>(i * sizes[b] + c)]);
    }
  }
}

void ExpectSame(const ceres::CostFunction& analytic, const std::vector<double>& r,
                const std::vector<std::vector<double>>& j,
                const std::vector<std::vector<double>>& params) {
  std::vector<double> ar;
  std::vector<std::vector<double>> aj;
  EvaluateCost(analytic, params, &ar, &aj);
  ASSERT_EQ(ar.size(), r.size());
  for (size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(ar[i], r[i], 1e-12 * (1 + std::abs(r[i])));
  for (size_t b = 0; b < j.size(); ++b)
    for (size_t k = 0; k < j[b].size(); ++k)
      EXPECT_NEAR(aj[b][k], j[b][k], 1e-9 * (1 + std::abs(j[b][k])))
          << "block " << b << " entry " << k;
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
    std::vector<double> r;
    std::vector<std::vector<double>> j;
    using V = ceres::AutoDiffCostFunction<Velocity, 2, 3, 3, 1>;
    using K = ceres::AutoDiffCostFunction<Kinematics, 2, 3, 3>;
    using T = ceres::AutoDiffCostFunction<TimeStep, 1, 1>;
    Append(V(new Velocity(velocity)), {a, b, dt1}, {0, 1, 2}, {3, 3, 1}, &r, &j);
    Append(K(new Kinematics(kinematics)), {a, b, dt1}, {0, 1}, {3, 3, 1}, &r, &j);
    Append(T(new TimeStep(time)), {a, b, dt1}, {2}, {3, 3, 1}, &r, &j);
    ExpectSame(SegmentCost(velocity, kinematics, time), r, j, {a, b, dt1});
    r.clear();
    j.clear();
    using A = ceres::AutoDiffCostFunction<Acceleration, 2, 3, 3, 3, 1, 1>;
    Append(A(new Acceleration(acceleration)), {a, b, c, dt1, dt2}, {0, 1, 2, 3, 4}, {3, 3, 3, 1, 1},
           &r, &j);
    ExpectSame(AccelerationCost(acceleration), r, j, {a, b, c, dt1, dt2});
  }
  Grid8 lethal(60, 60, 0.05, Point2(-1.5, -1.5), 0);
  lethal.at(30, 30) = 1;
  const GridF dist = mapping::DistanceField(lethal);
  std::vector<double> data(dist.data().begin(), dist.data().end());
  ceres::Grid2D<double, 1> grid(data.data(), 0, 60, 0, 60);
  const Obstacle::Interp interp(grid);
  const Obstacle obstacle{&interp, -1.5, -1.5, 0.05, 0.2, 0.35, 50, 0.1};
  const PathPoint pull{0.3, -0.2, 1};
  for (int t = 0; t < 50; ++t) {
    const std::vector<double> p = {0.5 * u(rng), 0.5 * u(rng), u(rng)};
    std::vector<double> r;
    std::vector<std::vector<double>> j;
    Append(ceres::AutoDiffCostFunction<Obstacle, 2, 3>(new Obstacle(obstacle)), {p}, {0}, {3}, &r,
           &j);
    Append(ceres::AutoDiffCostFunction<PathPoint, 2, 3>(new PathPoint(pull)), {p}, {0}, {3}, &r,
           &j);
    ExpectSame(PoseCost(&obstacle, &pull), r, j, {p});
    // Without a field or without a path point, those residuals are zero.
    std::vector<double> pr(r.begin(), r.begin() + 2), zeros(2, 0.0);
    std::vector<std::vector<double>> pj = {std::vector<double>(j[0].begin(), j[0].begin() + 6)};
    pr.insert(pr.end(), zeros.begin(), zeros.end());
    pj[0].resize(12, 0.0);
    ExpectSame(PoseCost(&obstacle, nullptr), pr, pj, {p});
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
  ASSERT_TRUE(r.feasible);
  double total_t = 0;
  for (size_t i = 0; i < r.band.poses.size(); ++i) {
    EXPECT_NEAR(r.band.poses[i].y, 0.0, 1e-3);
    EXPECT_NEAR(r.band.poses[i].theta, 0.0, 1e-2);
  }
  for (double dt : r.band.dts) total_t += dt;
  EXPECT_NEAR(2.0 / total_t, 0.22, 0.02);  // average speed close to v_max
  EXPECT_NEAR(r.v, 0.22, 0.02);
  EXPECT_NEAR(r.w, 0.0, 0.05);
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
  EXPECT_TRUE(r.feasible);
}

// The line search is one of Ceres' and named in the error otherwise; each choice keeps the band
// off the obstacle crossing its straight line, except "none", which stalls there (its option
// text says so).
TEST(ElasticBand, LineSearchChoicesAreValidatedAndBehaveAsDocumented) {
  ElasticBandOptions bad;
  bad.line_search = "golden";
  try {
    ElasticBand band(bad);
    FAIL() << "accepted line_search golden";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("line_search"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("golden"), std::string::npos) << e.what();
  }
  const Point2 obstacle(1.025, 0.025);
  for (const std::string choice : {"bisection", "cubic", "none"}) {
    ElasticBandOptions o;
    o.line_search = choice;
    ElasticBand band(o);
    band.SetDistanceField(FieldWith({obstacle}));
    BandResult r;
    for (int i = 0; i < 3; ++i) r = band.Optimize({0, 0, 0}, {2.0, 0, 0}, {{0, 0}, {2.0, 0}});
    double closest = HUGE_VAL;
    for (size_t i = 1; i + 1 < r.band.poses.size(); ++i)
      closest = std::min(closest, (r.band.poses[i].position() - obstacle).norm());
    if (choice == "none")
      EXPECT_LT(closest, o.min_obstacle_dist - 0.02) << choice;
    else
      EXPECT_GE(closest, o.min_obstacle_dist - 0.02) << choice;
  }
}

}  // namespace
}  // namespace imaginav::planning
