#include "experiment/schedule.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/error.h"
#include "test_util.h"

namespace imaginav::experiment {
namespace {

TEST(Shards, ParseKOfN) {
  const Shard s = ParseShard("2/7", "--shard");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 7);
  EXPECT_EQ(ParseShard("0/1", "--shard").count, 1);
  for (const char* bad : {"0/0", "5/4", "4/4", "x", "", "/3", "1/", "-1/3", "1/2/3", " 1/2"})
    EXPECT_THROW(ParseShard(bad, "--shard"), ValidationError) << bad;
}

TEST(Shards, EveryEpisodeRunsExactlyOnceAndTheCostsBalance) {
  const ExperimentConfig c = ExperimentConfig::Load(testing::SourcePath("experiments/paper.yaml"));
  const std::vector<EpisodeSpec> episodes = c.Episodes();
  std::vector<double> costs;
  for (const auto& e : episodes) costs.push_back(EpisodeCost(c, e));
  // Model agents cost more than the built-in ones on the same path.
  const double none = EpisodeCost(c, {0, "p1", "none", 1});
  EXPECT_GT(EpisodeCost(c, {0, "p1", "unet60", 1}), none);
  EXPECT_GT(EpisodeCost(c, {0, "p1", "unet100ext", 1}), EpisodeCost(c, {0, "p1", "unet60", 1}));
  for (int n : {1, 3, 7}) {
    const std::vector<int> shard = AssignShards(costs, n);
    EXPECT_EQ(shard, AssignShards(costs, n)) << "deterministic";
    std::vector<double> load(static_cast<size_t>(n), 0.0);
    for (size_t i = 0; i < shard.size(); ++i) {
      ASSERT_GE(shard[i], 0);
      ASSERT_LT(shard[i], n);
      load[static_cast<size_t>(shard[i])] += costs[i];  // each episode in exactly one shard
    }
    const double mean = std::accumulate(load.begin(), load.end(), 0.0) / n;
    for (double l : load) EXPECT_LE(std::abs(l - mean), 0.2 * mean) << n << " shards";
  }
}

TEST(Shards, TheSchedulesOfAllShardsCoverThePendingEpisodesOnce) {
  testing::TempDir tmp;
  const ExperimentConfig c = ExperimentConfig::Load(testing::SourcePath("experiments/paper.yaml"));
  std::vector<int> runs(c.Episodes().size(), 0);
  for (int k = 0; k < 3; ++k) {
    const Schedule s = MakeSchedule(c, tmp.path(), {k, 3});
    EXPECT_EQ(s.share, s.pending.size());  // nothing done yet
    for (size_t i : s.pending) {
      EXPECT_EQ(s.episodes[i].shard, k);
      ++runs[i];
    }
  }
  EXPECT_TRUE(std::all_of(runs.begin(), runs.end(), [](int r) { return r == 1; }));
}

}  // namespace
}  // namespace imaginav::experiment
