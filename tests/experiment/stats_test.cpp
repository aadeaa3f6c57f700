#include "experiment/stats.h"

#include <gtest/gtest.h>

#include "experiment/report.h"
#include "sim/metrics.h"

namespace imaginav::experiment {
namespace {

TEST(Bootstrap, IsDeterministicForASeedAndCoversTheMean) {
  const std::vector<double> x = {3.1, 2.7, 4.4, 3.9, 2.2, 5.0, 3.3, 3.8, 4.1, 2.9};
  const Interval a = BootstrapMeanCi(x, 0.95, 2000, 42), b = BootstrapMeanCi(x, 0.95, 2000, 42);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  const Interval c = BootstrapMeanCi(x, 0.95, 2000, 43);
  EXPECT_TRUE(c.low != a.low || c.high != a.high);
  double mean = 0;
  for (double v : x) mean += v / static_cast<double>(x.size());
  EXPECT_LT(a.low, mean);
  EXPECT_GT(a.high, mean);
  // Roughly the normal interval mean +- 1.96 sd / sqrt(n) (sd 0.86 here): width about 1.
  EXPECT_NEAR(a.high - a.low, 2 * 1.96 * 0.86 / std::sqrt(10.0), 0.25);
  const Interval one = BootstrapMeanCi({2.5}, 0.95, 100, 1);
  EXPECT_EQ(one.low, 2.5);
  EXPECT_EQ(one.high, 2.5);
  EXPECT_TRUE(std::isnan(BootstrapMeanCi({}, 0.95, 100, 1).low));
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 1.0), 4.0);
}

TEST(Wilcoxon, ExactSmallSamplesAndTheNormalApproximation) {
  // All of n positive: W+ = n(n+1)/2 and p = 2 / 2^n.
  SignedRankTest t = WilcoxonSignedRank({1, 2, 3, 4, 5});
  EXPECT_TRUE(t.exact);
  EXPECT_EQ(t.n, 5);
  EXPECT_DOUBLE_EQ(t.w_plus, 15);
  EXPECT_DOUBLE_EQ(t.p, 0.0625);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRank({-0.5, -1, -2, -3, -4, -7}).p, 2.0 / 64);
  // Zeros are dropped; a symmetric sample gives p = 1.
  t = WilcoxonSignedRank({0, 0, 1, -2, 3, -4, -1.5, 2.5, 0});
  EXPECT_EQ(t.n, 6);
  EXPECT_GT(t.p, 0.5);
  EXPECT_TRUE(std::isnan(WilcoxonSignedRank({0, 0}).p));
  // n = 60 without ties: W+ = 1830, z = (915 - 0.5) / sqrt(18452.5) = 6.73, p about 1.7e-11.
  std::vector<double> d;
  for (int i = 1; i <= 60; ++i) d.push_back(i);
  t = WilcoxonSignedRank(d);
  EXPECT_FALSE(t.exact);
  EXPECT_GT(t.p, 1e-12);
  EXPECT_LT(t.p, 1e-10);
  // Ties: mid-ranks; the normal approximation with the tie correction.
  t = WilcoxonSignedRank({1, 1, 1, 1, -1, 2, 2});
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.w_plus, 3 * 4 + 6.5 * 2 - 0);  // ranks of |1|: 3 each, of |2|: 6.5 each
  EXPECT_GT(t.p, 0.05);
}

EpisodeRow Row(const std::string& path, const std::string& agent, double length) {
  EpisodeRow r;
  r.cells.assign(sim::EpisodeColumns().size(), "0");
  r.cells[0] = "m";
  r.cells[1] = path;
  r.cells[2] = agent;
  r.cells[3] = "1";
  r.cells[5] = "goal_reached";
  const auto& c = sim::EpisodeColumns();
  r.cells[static_cast<size_t>(std::find(c.begin(), c.end(), "path_length_m") - c.begin())] =
      std::to_string(length);
  return r;
}

TEST(EpisodeStats, PairsByMapPathAndSeedAndIsByteIdentical) {
  std::vector<EpisodeRow> rows;
  for (int p = 0; p < 8; ++p) {
    rows.push_back(Row("p" + std::to_string(p), "none", 10.0 + p));
    rows.push_back(Row("p" + std::to_string(p), "mine", 11.0 + p + 0.01 * p));
  }
  const auto stats = EpisodeStats({"none", "mine"}, rows);
  const StatsRow* paired = nullptr;
  for (const auto& s : stats)
    if (s.metric == "path_length_m" && s.agent == "mine" && s.vs == "none") paired = &s;
  ASSERT_NE(paired, nullptr);
  EXPECT_EQ(paired->n, 8);
  EXPECT_NEAR(paired->mean, 1.035, 1e-9);
  EXPECT_DOUBLE_EQ(paired->test.p, 2.0 / 256);  // every difference positive
  for (const auto& s : stats) {
    EXPECT_NE(s.metric, "cycle_ms_mean");  // wall-clock metrics are left out
    EXPECT_NE(s.metric, "reason");
    EXPECT_NE(s.vs, "oracle");  // no oracle in this experiment
  }
  EXPECT_EQ(StatsCsv(stats), StatsCsv(EpisodeStats({"none", "mine"}, rows)));
  // A row's interval depends on its own data only, not on the other agents.
  rows.push_back(Row("p0", "third", 3.0));
  const auto more = EpisodeStats({"none", "mine", "third"}, rows);
  for (const auto& s : more) {
    if (s.metric == "path_length_m" && s.agent == "mine" && s.vs == "none") {
      EXPECT_EQ(s.ci_low, paired->ci_low);
    }
  }
}

}  // namespace
}  // namespace imaginav::experiment
