#include "experiment/report.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/metrics.h"

namespace imaginav::experiment {
namespace {

// A row with the given metric values (others 0).
EpisodeRow Row(const std::string& path, const std::string& agent, double length, double velocity,
               double clearance, int collisions) {
  EpisodeRow r;
  r.cells = {"m", path, agent, "1"};
  for (const auto& m : sim::EpisodeMetrics()) {
    std::string v = "0";
    if (m.column == "path_length_m") v = std::to_string(length);
    if (m.column == "avg_velocity_mps") v = std::to_string(velocity);
    if (m.column == "min_clearance_m") v = std::to_string(clearance);
    if (m.column == "collisions") v = std::to_string(collisions);
    if (m.column == "success") v = "1";
    if (m.column == "reason") v = "goal_reached";
    r.cells.push_back(v);
  }
  return r;
}

TEST(NavigationTable, SummariesFollowTheMetricTable) {
  const std::vector<EpisodeRow> rows = {
      Row("p1", "none", 2.0, 0.2, 0.5, 0), Row("p1", "oracle", 3.0, 0.1, 0.3, 0),
      Row("p2", "none", 4.0, 0.2, 0.4, 0), Row("p2", "oracle", 4.0, 0.2, 0.1, 1)};
  const NavigationTable t = SummariseEpisodes({"none", "oracle", "unet60"}, rows, true);
  EXPECT_TRUE(SummariseEpisodes({"none", "oracle", "unet60"}, rows, false).paper_agents.empty());
  EXPECT_EQ(t.paper_agents, (std::vector<std::string>{"none", "unet60"}));
  // Rows in the order the summaries give.
  std::vector<std::string> names;
  for (const auto& r : t.rows) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"trajectory_length_m",
                                             "duration_s",
                                             "avg_velocity_mps",
                                             "success_rate",
                                             "spl",
                                             "collisions",
                                             "under_object_share",
                                             "min_clearance_m",
                                             "safety_share_0.1",
                                             "length_vs_none_mean",
                                             "length_vs_none_max",
                                             "velocity_vs_none_mean",
                                             "velocity_vs_none_min",
                                             "jerk_rms",
                                             "curvature_mean",
                                             "episodes",
                                             "cycle_ms_p95",
                                             "fallback_s",
                                             "fallback_plans",
                                             "recoveries",
                                             "keepouts"}));
  const auto& len = *t.Find("trajectory_length_m");
  EXPECT_DOUBLE_EQ(len.ours[0], 3.0);
  EXPECT_DOUBLE_EQ(len.ours[1], 3.5);
  EXPECT_TRUE(std::isnan(len.ours[2]));  // no episodes
  EXPECT_DOUBLE_EQ(len.paper[0], 21.5);  // the paper's Table III for none
  EXPECT_DOUBLE_EQ(t.Find("collisions")->ours[1], 1.0);
  EXPECT_DOUBLE_EQ(t.Find("min_clearance_m")->ours[1], 0.1);
  EXPECT_DOUBLE_EQ(t.Find("length_vs_none_mean")->ours[1], (1.5 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(t.Find("length_vs_none_max")->ours[1], 1.5);
  EXPECT_DOUBLE_EQ(t.Find("velocity_vs_none_min")->ours[1], 0.5);
  EXPECT_DOUBLE_EQ(t.Find("episodes")->ours[0], 2.0);
  EXPECT_TRUE(std::isnan(t.Find("success_rate")->paper[0]));  // the paper has none
  const std::string csv = t.Csv();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "metric,none,oracle,unet60,paper:none,paper:unet60");
}

}  // namespace
}  // namespace imaginav::experiment
