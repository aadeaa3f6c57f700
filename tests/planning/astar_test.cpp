#include "planning/astar.h"

#include <gtest/gtest.h>

#include <random>

#include "mapping/costmap.h"

namespace imaginav::planning {
namespace {

Grid8 RandomCostmap(std::mt19937& rng, int w, int h) {
  Grid8 g(w, h, 0.05, Point2(0, 0), 0);
  std::uniform_int_distribution<int> c(0, 252), u(0, 99);
  for (auto& v : g.data()) {
    const int r = u(rng);
    v = r < 20 ? 254 : (r < 25 ? 255 : (r < 60 ? c(rng) : 0));
  }
  return g;
}

TEST(AStar, CostEqualsDijkstraOn200RandomGrids) {
  std::mt19937 rng(17);
  int solved = 0;
  for (int i = 0; i < 200; ++i) {
    Grid8 g = RandomCostmap(rng, 20 + i % 25, 15 + i % 30);
    g.at(0, 0) = 0;
    g.at(g.width() - 1, g.height() - 1) = 0;
    const Point2 s = g.CellCenter(0, 0), t = g.CellCenter(g.width() - 1, g.height() - 1);
    AStarOptions a, d;
    d.heuristic = false;
    const Plan pa = PlanPath(g, s, t, a), pd = PlanPath(g, s, t, d);
    ASSERT_EQ(pa.status, pd.status) << i;
    if (pa.status != PlanStatus::kOk) continue;
    ++solved;
    ASSERT_NEAR(pa.cost, pd.cost, 1e-9) << i;
    ASSERT_NEAR(PathCost(g, pa.cells, a.cost_weight), pa.cost, 1e-9);
    EXPECT_LE(pa.expanded, pd.expanded);
    for (const auto& c : pa.cells)
      ASSERT_LT(g.at(c.x(), c.y()) == 255 ? 0 : g.at(c.x(), c.y()), 253);
  }
  EXPECT_GT(solved, 100);
}

TEST(AStar, StatusesForBlockedStartGoalAndDisconnectedMaps) {
  Grid8 g(20, 20, 0.05, Point2(0, 0), 0);
  for (int y = 0; y < 20; ++y) g.at(10, y) = mapping::kLethalCost;  // a wall across the map
  EXPECT_EQ(PlanPath(g, g.CellCenter(2, 2), g.CellCenter(15, 2)).status, PlanStatus::kNoPath);
  EXPECT_EQ(PlanPath(g, g.CellCenter(10, 2), g.CellCenter(5, 2)).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(PlanPath(g, g.CellCenter(2, 2), g.CellCenter(10, 5)).status, PlanStatus::kGoalBlocked);
  EXPECT_EQ(PlanPath(g, g.CellCenter(2, 2), {5.0, 5.0}).status, PlanStatus::kOutOfMap);
  g.at(10, 7) = mapping::kInscribedCost;  // inscribed cells block as well
  EXPECT_EQ(PlanPath(g, g.CellCenter(2, 2), g.CellCenter(15, 2)).status, PlanStatus::kNoPath);
  g.at(10, 7) = 100;  // a costly gap lets the path through
  const Plan p = PlanPath(g, g.CellCenter(2, 2), g.CellCenter(15, 2));
  ASSERT_EQ(p.status, PlanStatus::kOk);
  EXPECT_TRUE(std::find(p.cells.begin(), p.cells.end(), Eigen::Vector2i(10, 7)) != p.cells.end());
}

TEST(AStar, ABlockedGoalEndsAtTheNearestUnblockedCellWithinTheGoalTolerance) {
  Grid8 g(20, 20, 0.05, Point2(0, 0), 0);
  for (int y = 8; y <= 12; ++y)
    for (int x = 8; x <= 12; ++x) g.at(x, y) = mapping::kLethalCost;  // 5 x 5 cells around (10, 10)
  const Point2 start = g.CellCenter(2, 2), goal = g.CellCenter(10, 10) + Point2(0.01, 0.0);
  AStarOptions o;
  EXPECT_EQ(PlanPath(g, start, goal, o).status, PlanStatus::kGoalBlocked);  // 0: the goal's cell
  o.goal_tolerance = 0.1;  // every unblocked centre is >= 0.14 m away
  EXPECT_EQ(PlanPath(g, start, goal, o).status, PlanStatus::kGoalBlocked);
  o.goal_tolerance = 0.15;
  const Plan p = PlanPath(g, start, goal, o);
  ASSERT_EQ(p.status, PlanStatus::kOk);
  EXPECT_EQ(p.cells.back(), Eigen::Vector2i(13, 10));  // 0.14 m; the three others are 0.15-0.16 m
  EXPECT_EQ(p.path.back(), g.CellCenter(13, 10));
  AStarOptions d = o;
  d.heuristic = false;
  const Plan pd = PlanPath(g, start, goal, d);
  ASSERT_EQ(pd.status, PlanStatus::kOk);
  EXPECT_NEAR(pd.cost, p.cost, 1e-9);
  EXPECT_EQ(pd.cells.back(), p.cells.back());
  // Equally near cells (0.15 m): the first in row-major order (the row below the block).
  o.goal_tolerance = 0.16;
  const Plan tie = PlanPath(g, start, g.CellCenter(10, 10), o);
  ASSERT_EQ(tie.status, PlanStatus::kOk);
  EXPECT_EQ(tie.cells.back(), Eigen::Vector2i(10, 7));
  // An unblocked goal is planned to as before, whatever the tolerance.
  const Plan free_goal = PlanPath(g, start, g.CellCenter(16, 16), o);
  ASSERT_EQ(free_goal.status, PlanStatus::kOk);
  EXPECT_EQ(free_goal.cells.back(), Eigen::Vector2i(16, 16));
  // A blocked start is not helped by it.
  EXPECT_EQ(PlanPath(g, g.CellCenter(10, 10), g.CellCenter(16, 16), o).status,
            PlanStatus::kStartBlocked);
  o.goal_tolerance = -0.1;
  EXPECT_THROW(o.Validate(), ValidationError);
  o.goal_tolerance = 1.5;
  EXPECT_THROW(o.Validate(), ValidationError);
}

TEST(AStar, StraightLineInFreeSpaceAndSmoothing) {
  Grid8 g(50, 50, 0.05, Point2(0, 0), 0);
  const Plan p = PlanPath(g, g.CellCenter(5, 5), g.CellCenter(45, 5));
  ASSERT_EQ(p.status, PlanStatus::kOk);
  EXPECT_NEAR(p.cost, 40 * 0.05, 1e-12);
  AStarOptions o;
  o.smooth = true;
  const Plan d = PlanPath(g, g.CellCenter(5, 5), g.CellCenter(40, 30), o);
  ASSERT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(d.path.size(), 2u);  // nothing in the way: start and goal
}

}  // namespace
}  // namespace imaginav::planning
