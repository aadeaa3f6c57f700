#include "planning/elastic_band.h"

#include <gtest/gtest.h>

#include <random>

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

}  // namespace
}  // namespace imaginav::planning
