// The statistics of an experiment's episodes (stats.csv). The seeds of one path are not
// independent evidence (the same room, start and goal), so every interval and test is by path:
// per agent and metric the mean and standard deviation over the episodes, and a 95 % cluster
// bootstrap interval of the mean that resamples paths, their seeds together; per agent, metric
// and baseline (`none`, `oracle`) the same of the paired differences agent - baseline over the
// episodes of the same map, path and seed, with the two-sided p-value of Wilcoxon's signed-rank
// test on the per-path mean differences. Each row says how many episodes and paths it rests on.
// The bootstrap is seeded per row from the row's names, so the file is byte-identical for the
// same episodes whatever else the folder holds.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace imaginav::experiment {

struct EpisodeRow;

struct Interval {
  double low = 0.0, high = 0.0;
};

// Type 7 quantile (linear between order statistics, as R's default) of `x`, q in [0, 1];
// NaN for an empty sample.
double Quantile(std::vector<double> x, double q);

// The percentile bootstrap interval of the mean at `level` (0.95: the 2.5 % and 97.5 %
// quantiles of `resamples` resampled means), drawn from a std::mt19937_64 seeded with `seed`.
// NaN bounds for an empty sample.
Interval BootstrapMeanCi(const std::vector<double>& x, double level, int resamples,
                         std::uint64_t seed);

// The same over clusters: each resample draws clusters with replacement, and its statistic is
// the mean over all values of the drawn clusters. Clusters of identical values give the interval
// of one value per cluster.
Interval ClusterBootstrapMeanCi(const std::vector<std::vector<double>>& clusters, double level,
                                int resamples, std::uint64_t seed);

struct SignedRankTest {
  int n = 0;           // non-zero differences (zeros are dropped, Wilcoxon's method)
  double w_plus = 0;   // the sum of the ranks of the positive differences (mid-ranks for ties)
  double p = NAN;      // two-sided p-value; NaN when n == 0
  bool exact = false;  // the exact null distribution (n <= 50, no ties), else the normal
                       // approximation with tie and continuity corrections (Boost.Math)
};
SignedRankTest WilcoxonSignedRank(const std::vector<double>& differences);

// Statistics options: the interval's level, the resamples and the seed the row seeds derive from.
struct StatsOptions {
  double level = 0.95;
  int resamples = 4000;
  std::uint64_t seed = 1;
};

// One row of stats.csv.
struct StatsRow {
  std::string metric, agent, vs;  // vs: "" for the agent's own values, else the baseline
  int n = 0;                      // episodes, or pairs
  int paths = 0;                  // the clusters they fall in (map and path)
  double mean = NAN, sd = NAN, ci_low = NAN, ci_high = NAN, median = NAN;
  SignedRankTest test;  // for paired rows
};

// Every numeric metric of sim::EpisodeMetrics() that is not wall-clock, for every agent, then
// the paired rows against `none` and `oracle` where the experiment has them.
std::vector<StatsRow> EpisodeStats(const std::vector<std::string>& agents,
                                   const std::vector<EpisodeRow>& rows,
                                   const StatsOptions& options = {});
// stats.csv: metric, agent, vs, n, paths, mean, sd, ci_low, ci_high, median, wilcoxon_w, p_value.
std::string StatsCsv(const std::vector<StatsRow>& stats);

}  // namespace imaginav::experiment
