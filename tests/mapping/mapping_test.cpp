#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/io.h"
#include "mapping/costmap.h"
#include "mapping/fused_map.h"
#include "test_util.h"

namespace imaginav::mapping {
namespace {

double Logit(double p) { return std::log(p / (1 - p)); }
using Slice = FusedMap::Slice;

TEST(FusedMap, LaserHitsAndMissesFollowOctomapLogOdds) {
  FusedMap m;
  const Point2 origin(0.025, 0.025), hit(1.025, 0.025), crossed(0.525, 0.025);
  m.InsertScan(origin, {hit}, {});
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, hit), Logit(0.7), 1e-5);
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, crossed), Logit(0.4), 1e-5);
  m.InsertScan(origin, {hit}, {});
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, hit), 2 * Logit(0.7), 1e-5);
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, crossed), 2 * Logit(0.4), 1e-5);
  for (int i = 0; i < 20; ++i) m.InsertScan(origin, {hit}, {});
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, hit), Logit(0.971), 1e-4);       // clamped
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, crossed), Logit(0.1192), 1e-4);  // clamped
  EXPECT_FALSE(m.Known(Slice::kLaser, {5.0, 5.0}));
  EXPECT_DOUBLE_EQ(m.Probability(Slice::kLaser, {5.0, 5.0}), 0.5);
}

TEST(FusedMap, BeamsWithoutReturnOnlyClearUpToMaxRange) {
  FusedMap m;
  m.InsertScan({0.025, 0.025}, {}, {{3.525, 0.025}});
  EXPECT_NEAR(m.LogOdds(Slice::kLaser, {2.025, 0.025}), Logit(0.4), 1e-5);
  EXPECT_LT(m.LogOdds(Slice::kLaser, {3.475, 0.025}), 0.0);
  EXPECT_FALSE(m.Known(Slice::kLaser, {3.8, 0.025}));
}

TEST(FusedMap, ImaginationUpdatesAndClampsOnItsOwnSlice) {
  FusedMap m;
  Grid8 occ(4, 1, 0.05, Point2(0, 0), 0);
  GridF mask(4, 1, 0.05, Point2(0, 0), 0.f);
  occ.at(0, 0) = 1;
  mask.at(1, 0) = 0.5f;   // free inside the mask: loses
  mask.at(2, 0) = 0.01f;  // free outside the mask: unchanged
  m.InsertImagination(occ, mask);
  EXPECT_NEAR(m.LogOdds(Slice::kImagination, occ.CellCenter(0, 0)), Logit(0.7), 1e-6);
  EXPECT_NEAR(m.LogOdds(Slice::kImagination, occ.CellCenter(1, 0)), Logit(0.4), 1e-6);
  EXPECT_FALSE(m.Known(Slice::kImagination, occ.CellCenter(2, 0)));
  EXPECT_FALSE(m.Known(Slice::kLaser, occ.CellCenter(0, 0)));
  for (int i = 0; i < 10; ++i) m.InsertImagination(occ, mask);
  EXPECT_NEAR(m.LogOdds(Slice::kImagination, occ.CellCenter(0, 0)), Logit(0.97), 1e-6);
  EXPECT_NEAR(m.LogOdds(Slice::kImagination, occ.CellCenter(1, 0)), Logit(0.12), 1e-6);
  // Seen occupied then free from nearby: three free updates undo two occupied ones and more.
  Grid8 free_now(4, 1, 0.05, Point2(0, 0), 0);
  GridF near_mask(4, 1, 0.05, Point2(0, 0), 1.f);
  FusedMap m2;
  m2.InsertImagination(occ, mask);
  m2.InsertImagination(occ, mask);
  for (int i = 0; i < 3; ++i) m2.InsertImagination(free_now, near_mask);
  EXPECT_NEAR(m2.LogOdds(Slice::kImagination, occ.CellCenter(0, 0)),
              2 * Logit(0.7) + 3 * Logit(0.4), 1e-6);
}

TEST(FusedMap, LaserMissThroughImaginedCellLeavesImaginationUnchanged) {
  FusedMap m;
  Grid8 occ(1, 1, 0.05, Point2(1.0, 0.0), 1);
  GridF mask(1, 1, 0.05, Point2(1.0, 0.0), 1.f);
  m.InsertImagination(occ, mask);
  const Point2 cell = occ.CellCenter(0, 0);
  const double before = m.LogOdds(Slice::kImagination, cell);
  for (int i = 0; i < 5; ++i) m.InsertScan({0.025, 0.025}, {{2.025, 0.025}}, {});
  EXPECT_LT(m.LogOdds(Slice::kLaser, cell), 0.0);  // the laser saw the floor free
  EXPECT_EQ(m.LogOdds(Slice::kImagination, cell), before);
  Grid8 fused(60, 20, 0.05, Point2(0, -0.5), 0);
  m.Rasterize(fused, true, true);
  const auto c = fused.WorldToCell(cell);
  EXPECT_EQ(fused.at(c.x(), c.y()), 1);  // occupied: the imagination slice says so
  Grid8 laser_only = fused;
  m.Rasterize(laser_only, true, false);
  EXPECT_EQ(laser_only.at(c.x(), c.y()), 0);
  const auto h = fused.WorldToCell({2.025, 0.025});
  EXPECT_EQ(laser_only.at(h.x(), h.y()), 1);
}

// The dense mirror gives the same rasters as walking the tree, inside and across its extent.
// The mirrored map inserts a scan through its own cell stamps and skips cells already clamped;
// every cell's log-odds must still equal the plain map's, which inserts through OctoMap's
// computeUpdate and updateNode: scans repeated from nearby origins until cells clamp, returns
// beyond max range, and returns outside the mirror.
TEST(FusedMap, MirroredInsertionEqualsOctomapCellByCell) {
  FusedMap plain, mirrored;
  mirrored.SetExtent({{-2.0, -2.0}, {2.0, 2.0}});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0), jitter(-0.03, 0.03);
  std::vector<Point2> hits, clear;
  for (int i = 0; i < 40; ++i) hits.emplace_back(u(rng), u(rng));  // some outside the mirror
  for (int i = 0; i < 10; ++i) clear.emplace_back(u(rng), u(rng));
  hits.emplace_back(3.9, 0.1);  // beyond max range (3.5 m): clears only
  for (int k = 0; k < 30; ++k) {
    const Point2 origin(0.3 + jitter(rng), -0.2 + jitter(rng));
    plain.InsertScan(origin, hits, clear);
    mirrored.InsertScan(origin, hits, clear);
  }
  int clamped = 0, known = 0;
  for (double y = -3.975; y < 4.0; y += 0.05)
    for (double x = -3.975; x < 4.0; x += 0.05) {
      const Point2 p(x, y);
      ASSERT_EQ(plain.Known(Slice::kLaser, p), mirrored.Known(Slice::kLaser, p)) << x << " " << y;
      ASSERT_EQ(plain.LogOdds(Slice::kLaser, p), mirrored.LogOdds(Slice::kLaser, p))
          << x << " " << y;
      known += plain.Known(Slice::kLaser, p);
      clamped += std::abs(plain.LogOdds(Slice::kLaser, p) - Logit(0.1192)) < 1e-4 ||
                 std::abs(plain.LogOdds(Slice::kLaser, p) - Logit(0.971)) < 1e-4;
    }
  EXPECT_GT(known, 1000);
  EXPECT_GT(clamped, 500);  // the skip was exercised
}

TEST(FusedMap, MirrorRasterEqualsTheTree) {
  FusedMap plain, mirrored;
  mirrored.SetExtent({{-3.0, -3.0}, {3.0, 3.0}});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 20; ++k) {
    const Point2 origin(u(rng), u(rng));
    std::vector<Point2> hits, clear;
    for (int i = 0; i < 30; ++i) hits.emplace_back(u(rng), u(rng));
    for (int i = 0; i < 10; ++i) clear.emplace_back(origin + Point2(u(rng), u(rng)));
    plain.InsertScan(origin, hits, clear);
    mirrored.InsertScan(origin, hits, clear);
    Grid8 occ(20, 20, 0.05, Point2(-0.5 + 0.05 * (k % 3), -0.5));
    GridF mask(20, 20, 0.05, occ.origin(), 0.f);
    for (size_t i = 0; i < occ.size(); ++i) {
      occ.data()[i] = (rng() % 3) == 0;
      mask.data()[i] = static_cast<float>((rng() % 100) / 100.0);
    }
    plain.InsertImagination(occ, mask);
    mirrored.InsertImagination(occ, mask);
  }
  for (const bool laser : {true, false})
    for (const bool imagination : {true, false}) {
      Grid8 a(90, 90, 0.05, Point2(-2.25, -2.25)), b = a;
      plain.Rasterize(a, laser, imagination);
      mirrored.Rasterize(b, laser, imagination);
      EXPECT_EQ(a.data(), b.data()) << laser << imagination;
    }
  // A window reaching beyond the mirror.
  Grid8 a(200, 200, 0.05, Point2(-5.0, -5.0)), b = a;
  plain.Rasterize(a, true, true);
  mirrored.Rasterize(b, true, true);
  EXPECT_EQ(a.data(), b.data());
}

TEST(FusedMap, OptionsAreValidated) {
  FusedMapOptions o;
  o.laser_hit = 0.3;
  EXPECT_THROW(FusedMap m(o), ValidationError);
  o = {};
  o.resolution = NAN;
  EXPECT_THROW(FusedMap m(o), ValidationError);
}

TEST(Costmap, InflationEqualsFormulaAtKnownDistances) {
  CostmapOptions o;
  o.inscribed_radius = 0.105;
  o.inflation_radius = 0.35;
  o.cost_scaling = 8.0;
  Grid8 lethal(41, 41, 0.05, Point2(0, 0), 0);
  lethal.at(20, 20) = 1;
  const Grid8 cost = Inflate(lethal, o);
  EXPECT_EQ(cost.at(20, 20), kLethalCost);
  EXPECT_EQ(cost.at(22, 20), kInscribedCost);  // 0.10 m
  for (const auto& [dx, dy] :
       std::vector<std::pair<int, int>>{{3, 0}, {3, 4}, {5, 0}, {4, 4}, {6, 2}}) {
    const double d = 0.05 * std::hypot(dx, dy);
    const int expected = static_cast<int>(std::lround(252.0 * std::exp(-8.0 * (d - 0.105))));
    EXPECT_EQ(cost.at(20 + dx, 20 + dy), expected) << dx << "," << dy;
  }
  EXPECT_EQ(cost.at(20 + 8, 20), kFreeCost);  // 0.40 m > inflation radius
  EXPECT_EQ(InflatedCost(0.0, o), kLethalCost);
  EXPECT_EQ(InflatedCost(0.36, o), kFreeCost);
  o.inflation_radius = 0.05;
  EXPECT_THROW(Inflate(lethal, o), ValidationError);
}

TEST(Costmap, MapServerRoundTripKeepsCosts) {
  testing::TempDir tmp;
  Grid8 lethal(30, 20, 0.05, Point2(-1.0, 2.0), 0);
  lethal.at(10, 10) = 1;
  const Grid8 cost = Inflate(lethal, {});
  OutputSet out(tmp.path());
  AddMapServerRaw(out, "costmap", cost);
  out.Commit();
  MapServerInfo info;
  ReadMapServer(tmp.File("costmap.yaml"), &info);
  EXPECT_DOUBLE_EQ(info.origin.x(), -1.0);
  const Grid8 back = ImageToGrid(DecodeImageFile(tmp.File("costmap.pgm")), 0.05, info.origin);
  EXPECT_EQ(back.data(), cost.data());
}

TEST(Costmap, WindowIsOnTheLatticeAroundTheRobot) {
  const Grid8 w = WindowAround({3.81, 6.23}, 5.0, 0.05);
  EXPECT_EQ(w.width(), 100);
  EXPECT_EQ(w.WorldToCell({3.81, 6.23}), Eigen::Vector2i(50, 50));
}

}  // namespace
}  // namespace imaginav::mapping
