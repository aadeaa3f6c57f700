#include "sim/episode.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace imaginav::sim {
namespace {

// A 7 m x 4 m room with one table5 (square top 1.6 m, four corner legs 1 m apart) on the
// straight line between start and goal.
world::Map TableRoom() {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  std::vector<world::Shape> walls = {world::Shape::Box(-1, -1, 8, 0),
                                     world::Shape::Box(-1, 4, 8, 5), world::Shape::Box(-1, 0, 0, 4),
                                     world::Shape::Box(7, 0, 8, 4)};
  world::MapPath path{"p1", {1.0, 2.0, 0.0}, {{6.0, 2.0}}};
  return world::Map::FromParts("table_room", {{0, 0}, {7, 4}}, walls, cat,
                               {{"table5", {3.5, 2.0, 0.0}}}, {path});
}

TEST(Episode, NoneDrivesUnderTheTableOracleGoesAround) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 120.0;
  const EpisodeResult none =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_TRUE(none.success) << EndReasonName(none.reason);
  EXPECT_EQ(none.collisions, 0);
  EXPECT_GT(none.share_under_objects, 0.05);
  const EpisodeResult oracle =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("oracle", {}, ""), o);
  EXPECT_TRUE(oracle.success) << EndReasonName(oracle.reason);
  EXPECT_EQ(oracle.collisions, 0);
  EXPECT_EQ(oracle.time_under_objects, 0.0);
  EXPECT_GT(oracle.path_length, none.path_length);
  EXPECT_GT(oracle.min_clearance, 0.0);
  // Deterministic for a seed (compute times aside).
  const EpisodeResult again =
      RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_EQ(again.path_length, none.path_length);
  EXPECT_EQ(again.duration, none.duration);
}

TEST(Episode, UnreachableGoalEndsWithNoPath) {
  const world::Catalog cat = world::Catalog::Load(testing::SourcePath("maps/objects.yaml"));
  // A wall splits the room; the goal lies behind it.
  std::vector<world::Shape> walls = {world::Shape::Box(-1, -1, 8, 0),
                                     world::Shape::Box(-1, 4, 8, 5), world::Shape::Box(-1, 0, 0, 4),
                                     world::Shape::Box(7, 0, 8, 4),
                                     world::Shape::Box(3.4, 0, 3.6, 4)};
  world::MapPath path{"p1", {1.0, 2.0, 0.0}, {{6.0, 2.0}}};
  const world::Map m = world::Map::FromParts("split", {{0, 0}, {7, 4}}, walls, cat, {}, {path});
  EpisodeOptions o;
  o.timeout = 60.0;
  o.no_path_timeout = 5.0;
  const EpisodeResult r = RunEpisode(m, m.paths()[0], *imagination::MakeAgent("none", {}, ""), o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reason, EndReason::kNoPath);
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
}  // namespace imaginav::sim

namespace imaginav::sim {
namespace {

TEST(Episode, ProfileCountsEveryCycleAndTimesTheStages) {
  const world::Map m = TableRoom();
  EpisodeOptions o;
  o.timeout = 30.0;
  const auto agent = imagination::MakeAgent("oracle", {}, "");
  Episode e(m, m.paths()[0], *agent, o);
  long steps = 0;
  while (e.Step()) ++steps;
  const StageProfile& p = e.profile();
  EXPECT_GE(p.cycles, steps - 1);
  EXPECT_LE(p.cycles, steps + 1);
  for (const int s : {StageProfile::kSense, StageProfile::kFuse, StageProfile::kImagine,
                      StageProfile::kPlan, StageProfile::kBand, StageProfile::kStep})
    EXPECT_GT(p.ms[s], 0.0) << StageProfile::Name(s);
  EXPECT_STREQ(StageProfile::Name(StageProfile::kBand), "band");
}

}  // namespace
}  // namespace imaginav::sim
