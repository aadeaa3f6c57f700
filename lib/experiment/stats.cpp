#include "experiment/stats.h"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/statistics/univariate_statistics.hpp>
#include <map>
#include <random>

#include "core/io.h"
#include "experiment/report.h"
#include "sim/metrics.h"

namespace imaginav::experiment {

double Quantile(std::vector<double> x, double q) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const double h = q * static_cast<double>(x.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

Interval ClusterBootstrapMeanCi(const std::vector<std::vector<double>>& clusters, double level,
                                int resamples, std::uint64_t seed) {
  if (clusters.empty()) return {NAN, NAN};
  std::vector<double> sums, counts;
  for (const auto& c : clusters) {
    double sum = 0.0;
    for (double v : c) sum += v;
    sums.push_back(sum);
    counts.push_back(static_cast<double>(c.size()));
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, clusters.size() - 1);
  std::vector<double> means(static_cast<size_t>(std::max(1, resamples)));
  for (double& m : means) {
    double sum = 0.0, count = 0.0;
    for (size_t i = 0; i < clusters.size(); ++i) {
      const size_t c = pick(rng);
      sum += sums[c];
      count += counts[c];
    }
    m = count > 0 ? sum / count : NAN;
  }
  const double tail = 0.5 * (1.0 - level);
  return {Quantile(means, tail), Quantile(means, 1.0 - tail)};
}

Interval BootstrapMeanCi(const std::vector<double>& x, double level, int resamples,
                         std::uint64_t seed) {
  std::vector<std::vector<double>> singletons;
  singletons.reserve(x.size());
  for (double v : x) singletons.push_back({v});
  return ClusterBootstrapMeanCi(singletons, level, resamples, seed);
}

SignedRankTest WilcoxonSignedRank(const std::vector<double>& differences) {
  std::vector<double> d;
  for (double v : differences)
    if (v != 0.0 && !std::isnan(v)) d.push_back(v);
  SignedRankTest t;
  t.n = static_cast<int>(d.size());
  if (t.n == 0) return t;
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  // Mid-ranks of |d|; the tie correction sums t^3 - t over the groups of equal magnitude.
  double tie_sum = 0.0;
  for (size_t i = 0; i < d.size();) {
    size_t j = i;
    while (j + 1 < d.size() && std::abs(d[j + 1]) == std::abs(d[i])) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k)
      if (d[k] > 0) t.w_plus += rank;
    const double group = static_cast<double>(j - i + 1);
    tie_sum += group * group * group - group;
    i = j + 1;
  }
  const double n = t.n;
  const double mean = n * (n + 1) / 4.0;
  if (t.n <= 50 && tie_sum == 0.0) {
    // Exact: the number of subsets of the ranks 1..n with each sum, divided by 2^n.
    const int max_sum = t.n * (t.n + 1) / 2;
    std::vector<double> count(static_cast<size_t>(max_sum) + 1, 0.0);
    count[0] = 1.0;
    for (int r = 1; r <= t.n; ++r)
      for (int s = max_sum; s >= r; --s)
        count[static_cast<size_t>(s)] += count[static_cast<size_t>(s - r)];
    const double total = std::ldexp(1.0, t.n);
    const int w = static_cast<int>(std::lround(t.w_plus));
    double lower = 0.0, upper = 0.0;
    for (int s = 0; s <= max_sum; ++s) {
      if (s <= w) lower += count[static_cast<size_t>(s)];
      if (s >= w) upper += count[static_cast<size_t>(s)];
    }
    t.p = std::min(1.0, 2.0 * std::min(lower, upper) / total);
    t.exact = true;
    return t;
  }
  const double var = n * (n + 1) * (2 * n + 1) / 24.0 - tie_sum / 48.0;
  if (!(var > 0)) return t;
  const double dev = std::max(0.0, std::abs(t.w_plus - mean) - 0.5);
  const boost::math::normal standard;
  t.p = std::min(1.0,
                 2.0 * boost::math::cdf(boost::math::complement(standard, dev / std::sqrt(var))));
  return t;
}

namespace {

// FNV-1a of the row's names: a seed per row that does not depend on the other rows.
std::uint64_t RowSeed(const StatsOptions& o, const StatsRow& r) {
  std::uint64_t h = 1469598103934665603ULL ^ o.seed;
  for (const std::string* s : {&r.metric, &r.agent, &r.vs}) {
    for (const unsigned char c : *s) h = (h ^ c) * 1099511628211ULL;
    h = (h ^ 0xFFu) * 1099511628211ULL;
  }
  return h;
}

// Values grouped by path (map/path), each path's values in seed order.
using ByPath = std::map<std::string, std::vector<double>>;

void Describe(const ByPath& by_path, const StatsOptions& o, StatsRow& r) {
  std::vector<double> x;
  std::vector<std::vector<double>> clusters;
  for (const auto& [path, values] : by_path) {
    if (values.empty()) continue;
    x.insert(x.end(), values.begin(), values.end());
    clusters.push_back(values);
  }
  r.n = static_cast<int>(x.size());
  r.paths = static_cast<int>(clusters.size());
  if (x.empty()) return;
  r.mean = boost::math::statistics::mean(x);
  r.sd = x.size() > 1 ? std::sqrt(boost::math::statistics::sample_variance(x)) : 0.0;
  const Interval ci = ClusterBootstrapMeanCi(clusters, o.level, o.resamples, RowSeed(o, r));
  r.ci_low = ci.low;
  r.ci_high = ci.high;
  r.median = Quantile(x, 0.5);
}

}  // namespace

std::vector<StatsRow> EpisodeStats(const std::vector<std::string>& agents,
                                   const std::vector<EpisodeRow>& rows, const StatsOptions& o) {
  std::vector<StatsRow> out;
  std::vector<std::string> baselines;
  for (const char* b : {"none", "oracle"})
    if (std::find(agents.begin(), agents.end(), b) != agents.end()) baselines.emplace_back(b);
  for (const auto& m : sim::EpisodeMetrics()) {
    if (m.kind == sim::Metric::Kind::kText || m.wall_clock) continue;
    // agent -> pair key (map/path/seed) -> (path key, value)
    std::map<std::string, std::map<std::string, std::pair<std::string, double>>> by_agent;
    for (const auto& r : rows) by_agent[r.cells[2]][r.PairKey()] = {r.PathKey(), r.Get(m.column)};
    for (const auto& a : agents) {
      StatsRow own;
      own.metric = m.column;
      own.agent = a;
      ByPath x;
      for (const auto& [key, v] : by_agent[a])
        if (!std::isnan(v.second)) x[v.first].push_back(v.second);
      Describe(x, o, own);
      out.push_back(own);
    }
    for (const auto& b : baselines)
      for (const auto& a : agents) {
        if (a == b) continue;
        StatsRow pair;
        pair.metric = m.column;
        pair.agent = a;
        pair.vs = b;
        ByPath d;
        const auto& base = by_agent[b];
        for (const auto& [key, v] : by_agent[a]) {
          const auto it = base.find(key);
          if (it != base.end() && !std::isnan(v.second) && !std::isnan(it->second.second))
            d[v.first].push_back(v.second - it->second.second);
        }
        Describe(d, o, pair);
        std::vector<double> path_means;
        for (const auto& [path, values] : d)
          if (!values.empty()) path_means.push_back(boost::math::statistics::mean(values));
        pair.test = WilcoxonSignedRank(path_means);
        out.push_back(pair);
      }
  }
  return out;
}

std::string StatsCsv(const std::vector<StatsRow>& stats) {
  CsvWriter csv({"metric", "agent", "vs", "n", "paths", "mean", "sd", "ci_low", "ci_high", "median",
                 "wilcoxon_w", "p_value"});
  auto num = [&](double v) { std::isnan(v) ? csv.Col("") : csv.Col(v); };
  for (const auto& r : stats) {
    csv.Col(r.metric).Col(r.agent).Col(r.vs).Col(static_cast<long long>(r.n));
    csv.Col(static_cast<long long>(r.paths));
    for (double v : {r.mean, r.sd, r.ci_low, r.ci_high, r.median}) num(v);
    if (r.vs.empty()) {
      csv.Col("").Col("");
    } else {
      num(r.test.n > 0 ? r.test.w_plus : NAN);
      num(r.test.p);
    }
    csv.EndRow();
  }
  return csv.str();
}

}  // namespace imaginav::experiment
