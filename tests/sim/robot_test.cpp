#include "sim/robot.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_util.h"

namespace imaginav::sim {
namespace {

TEST(Robot, IntegrationEqualsAnalyticArc) {
  // Constant (v, w) from the origin: a circle of radius v / w centred at (0, v / w).
  RobotDescription lim;
  lim.a_max = lim.alpha_max = 1e9;  // reach the command at once
  DiffDrive robot({0, 0, 0}, lim);
  const double v = 0.2, w = 0.5, dt = 0.01;
  for (int i = 0; i < 300; ++i) robot.Step(v, w, dt);
  const double t = 3.0, r = v / w;
  EXPECT_NEAR(robot.pose().x, r * std::sin(w * t), 1e-9);
  EXPECT_NEAR(robot.pose().y, r - r * std::cos(w * t), 1e-9);
  EXPECT_NEAR(robot.pose().theta, w * t, 1e-9);
  // Straight, then turning on the spot.
  DiffDrive s({1, 1, M_PI / 2}, lim);
  for (int i = 0; i < 100; ++i) s.Step(0.1, 0.0, 0.1);
  EXPECT_NEAR(s.pose().x, 1.0, 1e-9);
  EXPECT_NEAR(s.pose().y, 2.0, 1e-9);
  for (int i = 0; i < 10; ++i) s.Step(0.0, 1.0, 0.1);
  EXPECT_NEAR(s.pose().y, 2.0, 1e-9);
  EXPECT_NEAR(s.pose().theta, M_PI / 2 + 1.0, 1e-9);
}

TEST(Robot, LimitsSaturateVelocityAndAcceleration) {
  DiffDrive r({0, 0, 0});
  r.Step(1.0, 10.0, 0.01);
  EXPECT_NEAR(r.v(), 0.025, 1e-12);  // 2.5 m/s^2 for 0.01 s
  EXPECT_NEAR(r.w(), 0.032, 1e-12);
  for (int i = 0; i < 200; ++i) r.Step(1.0, 10.0, 0.01);
  EXPECT_DOUBLE_EQ(r.v(), 0.22);
  EXPECT_DOUBLE_EQ(r.w(), 2.84);
  r.Step(-1.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(r.v(), 0.0);  // no reversing by default
  RobotDescription bad;
  bad.v_max = 0;
  EXPECT_THROW(DiffDrive d({0, 0, 0}, bad), ValidationError);
}

TEST(Robot, CollisionAndUnderObjectAgainstHandPlacedShapes) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  // table3 at (0, 0): legs r = 0.15 at (+-0.4, +-0.4), square top 1.6 m; a wall box at x >= 2.
  const world::Map m =
      world::Map::FromParts("hand", {{-5, -5}, {5, 5}}, {world::Shape::Box(2.0, -5, 3.0, 5)}, cat,
                            {{"table3", {0, 0, 0}}});
  const double r = 0.105;
  EXPECT_TRUE(Collides(m, {0.4 + 0.15 + 0.1, 0.4}, r));  // 0.1 m from the leg surface
  EXPECT_FALSE(Collides(m, {0.4 + 0.15 + 0.11, 0.4}, r));
  EXPECT_TRUE(Collides(m, {1.9, 0.0}, r));  // 0.1 m from the wall
  EXPECT_FALSE(Collides(m, {1.89, 0.0}, r));
  EXPECT_TRUE(UnderObject(m, {0.0, 0.0}, r));  // between the legs, under the top
  EXPECT_FALSE(Collides(m, {0.0, 0.0}, r));
  EXPECT_TRUE(UnderObject(m, {0.8 + 0.1, 0.0}, r));  // disk overlaps the top's edge
  EXPECT_FALSE(UnderObject(m, {0.8 + 0.11, 0.0}, r));
}

}  // namespace
}  // namespace imaginav::sim
