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

// Resampling whole paths: three identical seeds per path give the interval of one seed, and a
// path's seeds move together (the interval is wider than one that treats them as independent).
TEST(Bootstrap, ClusterBootstrapResamplesWholePaths) {
  const std::vector<double> x = {3.1, 2.7, 4.4, 3.9, 2.2, 5.0, 3.3, 3.8, 4.1, 2.9};
  std::vector<std::vector<double>> one, three;
  std::vector<double> flat;
  for (double v : x) {
    one.push_back({v});
    three.push_back({v, v, v});
    flat.insert(flat.end(), {v, v, v});
  }
  const Interval a = ClusterBootstrapMeanCi(one, 0.95, 2000, 42);
  const Interval b = BootstrapMeanCi(x, 0.95, 2000, 42);
  EXPECT_DOUBLE_EQ(a.low, b.low);  // one value per cluster: the plain bootstrap
  EXPECT_DOUBLE_EQ(a.high, b.high);
  const Interval c = ClusterBootstrapMeanCi(three, 0.95, 2000, 42);
  EXPECT_DOUBLE_EQ(c.low, a.low);
  EXPECT_DOUBLE_EQ(c.high, a.high);
  const Interval naive = BootstrapMeanCi(flat, 0.95, 2000, 42);
  EXPECT_LT(naive.high - naive.low, 0.75 * (c.high - c.low));  // about 1 / sqrt(3) as wide
  // Clusters of unequal sizes: the statistic is the mean over the drawn values.
  const Interval d = ClusterBootstrapMeanCi({{1.0, 1.0, 1.0}, {4.0}}, 0.95, 4000, 1);
  EXPECT_DOUBLE_EQ(d.low, 1.0);
  EXPECT_DOUBLE_EQ(d.high, 4.0);
  EXPECT_TRUE(std::isnan(ClusterBootstrapMeanCi({}, 0.95, 100, 1).low));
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

EpisodeRow Row(const std::string& path, const std::string& agent, double length,
               const std::string& seed = "1") {
  EpisodeRow r;
  r.cells.assign(sim::EpisodeColumns().size(), "0");
  r.cells[0] = "m";
  r.cells[1] = path;
  r.cells[2] = agent;
  r.cells[3] = seed;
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

// Three seeds of a path are one piece of evidence: the paired test runs on the 8 per-path means,
// and with the seeds identical every row equals the one-seed row but for its episode count.
TEST(EpisodeStats, IntervalsAndTestsAreByPath) {
  std::vector<EpisodeRow> one, three;
  for (int p = 0; p < 8; ++p)
    for (const char* seed : {"1", "2", "3"}) {
      const std::string path = "p" + std::to_string(p);
      for (auto* rows : {&three, std::string(seed) == "1" ? &one : nullptr}) {
        if (!rows) continue;
        rows->push_back(Row(path, "none", 10.0 + p, seed));
        rows->push_back(Row(path, "mine", 11.0 + p + 0.01 * p, seed));
      }
    }
  const auto a = EpisodeStats({"none", "mine"}, one), b = EpisodeStats({"none", "mine"}, three);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i].n, 3 * a[i].n) << a[i].metric;
    EXPECT_EQ(b[i].paths, a[i].paths) << a[i].metric;
    if (std::isnan(a[i].mean)) continue;
    EXPECT_DOUBLE_EQ(b[i].ci_low, a[i].ci_low) << a[i].metric;
    EXPECT_DOUBLE_EQ(b[i].ci_high, a[i].ci_high) << a[i].metric;
    if (!a[i].vs.empty()) {
      EXPECT_EQ(b[i].test.n, a[i].test.n) << a[i].metric;
    }
  }
  for (const auto& s : b) {
    if (s.metric == "path_length_m" && s.agent == "mine" && s.vs == "none") {
      EXPECT_EQ(s.paths, 8);
      EXPECT_EQ(s.test.n, 8);                 // per-path means, not 24 episodes
      EXPECT_DOUBLE_EQ(s.test.p, 2.0 / 256);  // the one-seed p, not 2 / 2^24
    }
  }
  EXPECT_NE(StatsCsv(b).find("metric,agent,vs,n,paths,mean"), std::string::npos);
}

}  // namespace
}  // namespace imaginav::experiment
