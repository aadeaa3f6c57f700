#include "planning/planners.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "mapping/costmap.h"
#include "planning/dwa.h"

namespace imaginav::planning {
namespace {

// A distance field over [-2, 2] x [-2, 2] at 0.05 m with lethal cells where `lethal` says.
template <typename F>
GridF Field(F lethal) {
  Grid8 g(80, 80, 0.05, Point2(-2.0, -2.0), 0);
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      if (lethal(g.CellCenter(x, y))) g.at(x, y) = 1;
  return mapping::DistanceField(g);
}

// Drives the planner's commands for `seconds` with a robot that follows them exactly, from
// `pose`, as the episode's control cycle does at 10 Hz. Returns the final pose and the nearest
// the robot came to an obstacle of `field`.
struct Drive {
  Pose2 pose;
  double min_distance = HUGE_VAL;
  int infeasible = 0;
};
Drive DriveFor(LocalPlanner& planner, const GridF& field, Pose2 pose, const Pose2& target,
               const std::vector<Point2>& path, double seconds) {
  Drive d{pose};
  planner.SetCostmap(field);
  for (int k = 0; k < static_cast<int>(seconds * 10); ++k) {
    const VelocityCommand c = planner.Compute(d.pose, target, path);
    if (!c.feasible) ++d.infeasible;
    planner.SetVelocity(c.v, c.w);
    for (int s = 0; s < 10; ++s) {  // 0.1 s in ten steps
      d.pose = {d.pose.x + c.v * 0.01 * std::cos(d.pose.theta),
                d.pose.y + c.v * 0.01 * std::sin(d.pose.theta),
                NormalizeAngle(d.pose.theta + c.w * 0.01)};
      const Eigen::Vector2i cell = field.WorldToCell(d.pose.position());
      d.min_distance = std::min(d.min_distance, static_cast<double>(field.at(cell.x(), cell.y())));
    }
  }
  return d;
}

std::vector<Point2> StraightPath(double length) {
  std::vector<Point2> path;
  for (int i = 0; i <= static_cast<int>(length / 0.05); ++i) path.emplace_back(0.05 * i, 0.0);
  return path;
}

TEST(Dwa, FollowsAStraightPathAtFullSpeed) {
  Dwa dwa;
  const GridF free = Field([](const Point2&) { return false; });
  const Drive d = DriveFor(dwa, free, {0, 0, 0}, {1.9, 0, 0}, StraightPath(1.9), 3.0);
  EXPECT_EQ(d.infeasible, 0);
  EXPECT_NEAR(d.pose.y, 0.0, 0.02);
  EXPECT_NEAR(d.pose.theta, 0.0, 0.05);
  EXPECT_NEAR(d.pose.x, 3.0 * 0.22, 0.05);  // v_max from the first cycle (a_max T > v_max)
}

TEST(Dwa, StopsBeforeAWallAcrossThePath) {
  Dwa dwa;
  const GridF wall = Field([](const Point2& p) { return p.x() >= 0.6 && p.x() < 0.7; });
  const Drive d = DriveFor(dwa, wall, {0, 0, 0}, {1.5, 0, 0}, StraightPath(1.5), 10.0);
  EXPECT_GT(d.min_distance, dwa.options().robot_radius);  // never touched the wall
  EXPECT_LT(d.pose.x, 0.6);
  EXPECT_GT(d.pose.x, 0.2);  // it did drive toward it
}

TEST(Dwa, TurnsInPlaceWhenTheGoalIsBehind) {
  Dwa dwa;
  const GridF free = Field([](const Point2&) { return false; });
  std::vector<Point2> path;
  for (int i = 0; i <= 30; ++i) path.emplace_back(-0.05 * i, 0.0);
  dwa.SetCostmap(free);
  const VelocityCommand c = dwa.Compute({0, 0, 0}, {-1.5, 0, M_PI}, path);
  ASSERT_TRUE(c.feasible);
  EXPECT_NEAR(c.v, 0.0, 1e-9);
  EXPECT_GT(std::abs(c.w), 0.2);
  // Held for a few seconds, it turns around and then drives toward the goal.
  const Drive d = DriveFor(dwa, free, {0, 0, 0}, {-1.5, 0, M_PI}, path, 6.0);
  EXPECT_LT(d.pose.x, -0.2);
  EXPECT_NEAR(std::abs(d.pose.theta), M_PI, 0.3);
}

TEST(Dwa, RespectsTheDynamicWindowAndReportsNoMotion) {
  DwaOptions o;
  o.a_max = 0.5;  // 0.05 m/s per 0.1 s cycle
  o.alpha_max = 1.0;
  Dwa dwa(o);
  const GridF free = Field([](const Point2&) { return false; });
  dwa.SetCostmap(free);
  dwa.SetVelocity(0.1, 0.0);
  const VelocityCommand c = dwa.Compute({0, 0, 0}, {1.5, 0, 0}, StraightPath(1.5));
  EXPECT_LE(c.v, 0.15 + 1e-9);
  EXPECT_GE(c.v, 0.05 - 1e-9);
  EXPECT_LE(std::abs(c.w), 0.1 + 1e-9);
  for (const DwaTrajectory& t : dwa.trajectories()) EXPECT_GE(t.v, 0.0);  // no reversing
  // Where the robot already stands too close (the quantised field), it may only move away.
  const GridF near = Field([](const Point2& p) { return p.x() > 0.08 && p.x() < 0.2; });
  dwa.SetCostmap(near);
  dwa.Reset();
  const VelocityCommand away = dwa.Compute({0, 0, 0}, {1.5, 0, 0}, StraightPath(1.5));
  ASSERT_TRUE(away.feasible);
  for (const DwaTrajectory& t : dwa.trajectories())
    if (t.valid && t.v > 0.0) {
      EXPECT_GT(std::abs(t.w), 0.0);  // no straight step into the wall
    }
  // Outside the local costmap nothing is known: every trajectory is rejected, the cycle fails.
  dwa.SetCostmap(near);
  EXPECT_FALSE(dwa.Compute({5, 5, 0}, {6.5, 5, 0}, {}).feasible);
  o.vx_samples = 0;
  EXPECT_THROW(Dwa{o}, ValidationError);
}

TEST(Planners, ChosenByNameWithOneLineErrors) {
  EXPECT_EQ(ParseLocalPlanner("dwa", "local_planner"), LocalPlannerKind::kDwa);
  EXPECT_EQ(ParseGlobalPlanner("dijkstra", "global_planner"), GlobalPlannerKind::kDijkstra);
  EXPECT_STREQ(LocalPlannerName(LocalPlannerKind::kBand), "band");
  EXPECT_STREQ(GlobalPlannerName(GlobalPlannerKind::kAStar), "astar");
  try {
    ParseGlobalPlanner("navfn", "global_planner");
    FAIL();
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("astar or dijkstra"), std::string::npos) << e.what();
  }
  EXPECT_NE(dynamic_cast<Dwa*>(MakeLocalPlanner(LocalPlannerKind::kDwa, {}).get()), nullptr);
  EXPECT_NE(dynamic_cast<ElasticBand*>(MakeLocalPlanner(LocalPlannerKind::kBand, {}).get()),
            nullptr);
}

// Dijkstra (NavFn's search) against A* on the same costmaps: the same optimal cost, at least as
// many cells expanded.
TEST(Planners, DijkstraCostEqualsAStarOn200RandomGrids) {
  std::mt19937 rng(29);
  std::uniform_int_distribution<int> c(0, 252), u(0, 99);
  const auto astar = MakeGlobalPlanner(GlobalPlannerKind::kAStar, {});
  const auto dijkstra = MakeGlobalPlanner(GlobalPlannerKind::kDijkstra, {});
  int solved = 0, more = 0;
  for (int i = 0; i < 200; ++i) {
    Grid8 g(20 + i % 25, 15 + i % 30, 0.05, Point2(0, 0), 0);
    for (auto& v : g.data()) {
      const int r = u(rng);
      v = r < 20 ? 254 : (r < 25 ? 255 : (r < 60 ? c(rng) : 0));
    }
    g.at(0, 0) = 0;
    g.at(g.width() - 1, g.height() - 1) = 0;
    const Point2 s = g.CellCenter(0, 0), t = g.CellCenter(g.width() - 1, g.height() - 1);
    const Plan a = astar->MakePlan(g, s, t), d = dijkstra->MakePlan(g, s, t);
    ASSERT_EQ(a.status, d.status) << i;
    if (a.status != PlanStatus::kOk) continue;
    ++solved;
    ASSERT_NEAR(a.cost, d.cost, 1e-9) << i;
    EXPECT_GE(d.expanded, a.expanded) << i;
    more += d.expanded > a.expanded;
  }
  EXPECT_GT(solved, 100);
  EXPECT_GT(more, solved / 2);  // the heuristic does save work
}

// The registries: every planner is found by its name, builds, and round-trips through its
// name; an unknown name is refused listing the registry's names.
TEST(PlannerRegistry, EveryEntryIsFoundByNameAndBuilds) {
  ASSERT_EQ(LocalPlannerNames(), (std::vector<std::string>{"band", "dwa"}));
  ASSERT_EQ(GlobalPlannerNames(), (std::vector<std::string>{"astar", "dijkstra"}));
  LocalPlannerOptions local;
  for (const auto& e : LocalPlanners()) {
    EXPECT_EQ(ParseLocalPlanner(e.name, "local_planner"), e.kind);
    EXPECT_STREQ(LocalPlannerName(e.kind), e.name);
    EXPECT_NE(MakeLocalPlanner(e.kind, local), nullptr) << e.name;
  }
  for (const auto& e : GlobalPlanners()) {
    EXPECT_EQ(ParseGlobalPlanner(e.name, "global_planner"), e.kind);
    EXPECT_STREQ(GlobalPlannerName(e.kind), e.name);
    EXPECT_NE(MakeGlobalPlanner(e.kind, AStarOptions{}), nullptr) << e.name;
  }
  try {
    ParseLocalPlanner("teb", "local_planner");
    ADD_FAILURE() << "an unknown planner was accepted";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("band"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dwa"), std::string::npos) << e.what();
  }
  // Dijkstra is the same search without the heuristic: the same cost on an open grid.
  Grid8 open(40, 40, 0.05, Point2(0, 0), 0);
  const Plan a =
      MakeGlobalPlanner(GlobalPlannerKind::kAStar, {})->MakePlan(open, {0.1, 0.1}, {1.8, 1.2});
  const Plan d =
      MakeGlobalPlanner(GlobalPlannerKind::kDijkstra, {})->MakePlan(open, {0.1, 0.1}, {1.8, 1.2});
  ASSERT_FALSE(a.path.empty());
  EXPECT_NEAR(a.cost, d.cost, 1e-9);
}

}  // namespace
}  // namespace imaginav::planning
