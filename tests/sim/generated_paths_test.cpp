// The generator's paths against the episodes that drive them: both plan with the same global
// costmap and planner, and `oracle` completes every path of a small generated set.
#include <gtest/gtest.h>

#include <filesystem>

#include "scenario/generator.h"
#include "sim/episode.h"
#include "test_util.h"

namespace imaginav::sim {
namespace {

namespace fs = std::filesystem;
using testing::SourcePath;
using testing::TempDir;

struct GeneratedSet {
  std::vector<world::Map> maps;
};

// `count` small rooms of seed 515, checked with `planning`.
GeneratedSet Generate(const TempDir& tmp, int count,
                      const planning::GlobalPlanningOptions& planning) {
  if (!fs::exists(tmp.File("objects.yaml")))
    fs::copy_file(SourcePath("maps/objects.yaml"), tmp.File("objects.yaml"));
  scenario::GeneratorOptions o;
  o.role = "dev";
  o.prefix = "g";
  o.room_min = 7.0;
  o.room_max = 9.0;
  o.planning = planning;
  GeneratedSet set;
  for (int i = 0; i < count; ++i) {
    const scenario::GeneratedMap g =
        scenario::GenerateMap(o, tmp.File("objects.yaml"), tmp.path(), 515, i);
    set.maps.push_back(world::Map::Parse(g.text, tmp.File(g.file)));
  }
  return set;
}

TEST(GeneratedPaths, TheGeneratorsDefaultsAreTheDefaultEpisodesPlanning) {
  const EpisodeOptions defaults;
  const planning::GlobalPlanningOptions episode = defaults.Resolve().GlobalPlanning();
  const planning::GlobalPlanningOptions generator = scenario::GeneratorOptions{}.planning;
  EXPECT_EQ(episode.resolution, generator.resolution);
  EXPECT_EQ(episode.costmap.inscribed_radius, generator.costmap.inscribed_radius);
  EXPECT_EQ(episode.costmap.inflation_radius, generator.costmap.inflation_radius);
  EXPECT_EQ(episode.costmap.cost_scaling, generator.costmap.cost_scaling);
  EXPECT_EQ(episode.planner, generator.planner);
  EXPECT_EQ(episode.astar.cost_weight, generator.astar.cost_weight);
  EXPECT_EQ(episode.astar.heuristic, generator.astar.heuristic);
  EXPECT_EQ(episode.astar.smooth, generator.astar.smooth);
}

TEST(GeneratedPaths, PathsAreCheckedWithTheEpisodesRobotAndPlanner) {
  // A wider robot: the episode's global costmap blocks 0.35 m around obstacles.
  EpisodeOptions wide;
  wide.robot.radius = 0.35;
  const scenario::GeneratorOptions check = [&] {
    scenario::GeneratorOptions c;
    c.planning = wide.Resolve().GlobalPlanning();
    return c;
  }();
  TempDir tmp;
  int unreachable = 0, paths = 0;
  for (const world::Map& m : Generate(tmp, 8, wide.Resolve().GlobalPlanning()).maps)
    for (const world::MapPath& p : m.paths()) {
      ++paths;
      EXPECT_TRUE(scenario::PathReachable(m, p.start.position(), p.goals.back(), check))
          << m.name() << " " << p.name;
    }
  EXPECT_EQ(paths, 24);
  // A check with the default episode's 0.15 m admits paths the wide robot cannot plan.
  for (const world::Map& m : Generate(tmp, 8, planning::GlobalPlanningOptions{}).maps)
    for (const world::MapPath& p : m.paths())
      unreachable += !scenario::PathReachable(m, p.start.position(), p.goals.back(), check);
  EXPECT_GT(unreachable, 0);
}

TEST(GeneratedPaths, OracleCompletesEveryPathOfASmallSetWithoutContact) {
  TempDir tmp;
  EpisodeOptions o;
  const auto oracle = imagination::MakeAgent("oracle", {}, "");
  int episodes = 0;
  for (const world::Map& m : Generate(tmp, 5, o.Resolve().GlobalPlanning()).maps)
    for (const world::MapPath& p : m.paths()) {
      const EpisodeResult r = RunEpisode(m, p, *oracle, o);
      ++episodes;
      EXPECT_TRUE(r.success) << m.name() << " " << p.name << ": " << EndReasonName(r.reason);
      EXPECT_EQ(r.collisions, 0) << m.name() << " " << p.name;
    }
  EXPECT_EQ(episodes, 15);
}

}  // namespace
}  // namespace imaginav::sim
