#include "sensing/egocentric.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace imaginav::sensing {
namespace {

using world::Map;

Map OneObject(const std::string& type, const Pose2& pose) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  return Map::FromParts("one", {{-10, -10}, {10, 10}}, {}, cat, {{type, pose}});
}

TEST(Window, RobotSitsInTheCentreCellOnTheGlobalLattice) {
  for (int size : {60, 100}) {
    const Point2 robot(3.81, 6.23);
    const Grid8 g = MakeWindow(robot, size);
    EXPECT_EQ(g.WorldToCell(robot), Eigen::Vector2i(size / 2, size / 2));
    EXPECT_NEAR(std::remainder(g.origin().x(), 0.05), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(g.origin().y(), 0.05), 0.0, 1e-9);
    EXPECT_NEAR(g.Extent().max.x() - g.Extent().min.x(), size * 0.05, 1e-9);
  }
  // On and near cell boundaries too.
  for (int k = -400; k < 400; ++k)
    for (double eps : {0.0, 1e-12, -1e-12, 0.02, 0.049}) {
      const Point2 p(k * 0.05 + eps, 0.7 + k * 0.0125 + eps);
      ASSERT_EQ(MakeWindow(p, 60).WorldToCell(p), Eigen::Vector2i(30, 30)) << k;
    }
}

TEST(GroundTruth, KnownObjectAtKnownOffsetLandsInExpectedCells) {
  // chair3: round seat r = 0.6 around (1.0, 0.5); its legs lie inside the seat.
  const Map m = OneObject("chair3", {1.0, 0.5, 0.0});
  const Point2 robot(0.01, 0.01);  // lattice cell 0: origin60 = (-1.5, -1.5)
  for (int size : {60, 100}) {
    const Grid8 gt = GroundTruth(m, robot, size, false);
    EXPECT_NEAR(gt.origin().x(), -size / 2 * 0.05, 1e-12);
    int n = 0, expected = 0;
    for (int iy = 0; iy < size; ++iy)
      for (int ix = 0; ix < size; ++ix) {
        const Point2 c = gt.CellCenter(ix, iy);
        const bool in = (c - Point2(1.0, 0.5)).norm() <= 0.6;
        ASSERT_EQ(gt.at(ix, iy), in) << size << " " << ix << "," << iy;
        n += gt.at(ix, iy);
        expected += in;
      }
    EXPECT_EQ(n, expected);
    // Cell of the seat centre: x = 1.0 -> ix = (1.0 + size/2*0.05) / 0.05.
    EXPECT_EQ(gt.at(static_cast<int>((1.0 + size / 2 * 0.05) / 0.05 + 1e-9),
                    static_cast<int>((0.5 + size / 2 * 0.05) / 0.05 + 1e-9)),
              1);
  }
  // The 60 window ends at x = 1.5, the seat reaches 1.6: it is clipped there, complete at 100.
  const Grid8 g60 = GroundTruth(m, robot, 60, false), g100 = GroundTruth(m, robot, 100, false);
  int n60 = 0, n100 = 0;
  for (auto v : g60.data()) n60 += v;
  for (auto v : g100.data()) n100 += v;
  EXPECT_LT(n60, n100);
  EXPECT_NEAR(n100 * 0.0025, M_PI * 0.36, 2 * M_PI * 0.6 * 0.05);
}

TEST(GroundTruth, ExtendedAddsExactlyTheFivePixelDilation) {
  const Map m = Map::Load(testing::SourcePath("maps/test/scenario6.yaml"));
  for (const Point2& robot : {Point2(3.8, 6.2), Point2(16.0, 10.0), Point2(9.6, 5.1)}) {
    for (int size : {60, 100}) {
      const Grid8 ext = GroundTruth(m, robot, size, true);
      const Grid8 normal = GroundTruth(m, robot, size, false);
      const Grid8 big = GroundTruth(m, robot, size + 2 * kExtendPixels, false);
      ASSERT_TRUE(ext.SameGeometry(normal));
      int added = 0;
      for (int iy = 0; iy < size; ++iy)
        for (int ix = 0; ix < size; ++ix) {
          bool near = false;
          for (int dy = -5; dy <= 5 && !near; ++dy)
            for (int dx = -5; dx <= 5 && !near; ++dx)
              near = dx * dx + dy * dy <= 25 && big.at(ix + 5 + dx, iy + 5 + dy);
          ASSERT_EQ(ext.at(ix, iy), near) << ix << "," << iy;
          if (normal.at(ix, iy)) {
            ASSERT_EQ(ext.at(ix, iy), 1);
          }
          added += ext.at(ix, iy) && !normal.at(ix, iy);
        }
      EXPECT_GT(added, 0);
    }
  }
}

TEST(Observation, FreeAlongBeamsHitsLabelledUnknownBehind) {
  // table2 legs at (+-0.7, +-0.7) r = 0.15; robot 1 m right of the table centre.
  const Map m = OneObject("table2", {0.0, 0.0, 0.0});
  LaserOptions o;
  o.noise_sigma = 0.0;
  const SemanticLaser laser(m, o);
  const Pose2 pose{1.6, 0.7, M_PI};  // facing the leg at (0.7, 0.7), 0.75 m to its surface
  const Scan scan = laser.Cast(pose, nullptr);
  const Grid8 obs = ObservationGrid(scan, 60);
  const auto at = [&](double x, double y) {
    const auto c = obs.WorldToCell({x, y});
    return obs.at(c.x(), c.y());
  };
  EXPECT_EQ(obs.WorldToCell(pose.position()), Eigen::Vector2i(30, 30));
  EXPECT_EQ(at(1.6, 0.7), kFree);
  EXPECT_EQ(at(1.2, 0.7), kFree);
  EXPECT_EQ(at(0.8499, 0.7001), kTable);  // the return of beam 0
  EXPECT_EQ(at(0.5, 0.7), kUnknown);      // inside / behind the leg
  EXPECT_EQ(at(0.3, 0.72), kUnknown);
  EXPECT_EQ(at(2.5, 0.7), kFree);  // beams without return clear up to the window border
  int table = 0, free = 0;
  for (auto v : obs.data()) {
    table += v == kTable;
    free += v == kFree;
    ASSERT_NE(v, kChair);
    ASSERT_NE(v, kWall);
  }
  EXPECT_GT(table, 4);
  EXPECT_GT(free, 1500);

  const Grid8 big = EmbedObservation(obs, 100);
  EXPECT_EQ(big.WorldToCell(pose.position()), Eigen::Vector2i(50, 50));
  EXPECT_TRUE(big.origin().isApprox(MakeWindow(pose.position(), 100).origin()));
  for (int iy = 0; iy < 100; ++iy)
    for (int ix = 0; ix < 100; ++ix) {
      const bool inner = ix >= 20 && ix < 80 && iy >= 20 && iy < 80;
      ASSERT_EQ(big.at(ix, iy),
                inner ? obs.at(ix - 20, iy - 20) : static_cast<unsigned char>(kUnknown));
    }
  const Grid8 hits = ObjectHits(obs);
  int nh = 0;
  for (auto v : hits.data()) nh += v;
  EXPECT_EQ(nh, table);
}

TEST(Observation, OneHotHasExactlyOneChannelPerCell) {
  const Map m = Map::Load(testing::SourcePath("maps/test/scenario6.yaml"));
  const SemanticLaser laser(m);
  std::mt19937_64 rng(3);
  const Grid8 obs = ObservationGrid(laser.Cast({3.8, 7.6, 1.5708}, &rng), 60);
  const std::vector<float> x = OneHot(obs);
  ASSERT_EQ(x.size(), 5u * 3600);
  bool chair = false, table = false;
  for (size_t i = 0; i < 3600; ++i) {
    float sum = 0;
    for (int c = 0; c < kNumChannels; ++c) sum += x[c * 3600 + i];
    ASSERT_EQ(sum, 1.0f);
    ASSERT_EQ(x[obs.data()[i] * 3600 + i], 1.0f);
    chair |= obs.data()[i] == kChair;
    table |= obs.data()[i] == kTable;
  }
  EXPECT_TRUE(chair);
  EXPECT_TRUE(table);
}

TEST(WallMask, MarksWallCells) {
  const Map m = Map::Load(testing::SourcePath("maps/test/scenario6.yaml"));
  const Grid8 w = WallMask(m, {-4.0, 0.0}, 60);
  EXPECT_EQ(w.at(0, 30), 1);   // x = -5.5: wall
  EXPECT_EQ(w.at(30, 30), 0);  // the robot cell
}

}  // namespace
}  // namespace imaginav::sensing
