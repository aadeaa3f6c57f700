#include "sim/metrics.h"

#include <cmath>

#include "core/error.h"

namespace imaginav::sim {

const char* EndReasonName(EndReason r) {
  switch (r) {
    case EndReason::kGoalReached:
      return "goal_reached";
    case EndReason::kCollision:
      return "collision";
    case EndReason::kTimeout:
      return "timeout";
    case EndReason::kNoPath:
      return "no_path";
    case EndReason::kStuck:
      return "stuck";
  }
  return "unknown";
}

const std::vector<Metric>& EpisodeMetrics() {
  using K = Metric::Kind;
  using A = Aggregate;
  using R = const EpisodeResult&;
  static const std::vector<Metric> metrics = {
      {"success",
       "0/1",
       "1 when every goal of the path was reached",
       K::kInteger,
       [](R r) { return r.success ? 1.0 : 0.0; },
       nullptr,
       {{"success_rate", A::kMean, 40}, {"episodes", A::kCount, 120}}},
      {"reason",
       "",
       "why the episode ended: goal_reached, collision, timeout, no_path, stuck",
       K::kText,
       nullptr,
       [](R r) { return std::string(EndReasonName(r.reason)); },
       {}},
      {"path_length_m",
       "m",
       "distance driven by the robot centre",
       K::kReal,
       [](R r) { return r.path_length; },
       nullptr,
       {{"trajectory_length_m", A::kMean, 10, &paper::Navigation::length},
        {"length_vs_none_mean", A::kVsNoneMean, 80},
        {"length_vs_none_max", A::kVsNoneMax, 90}}},
      {"duration_s",
       "s",
       "simulated time until the episode ended",
       K::kReal,
       [](R r) { return r.duration; },
       nullptr,
       {{"duration_s", A::kMean, 20, &paper::Navigation::duration}}},
      {"avg_velocity_mps",
       "m/s",
       "path_length_m / duration_s",
       K::kReal,
       [](R r) { return r.average_velocity; },
       nullptr,
       {{"avg_velocity_mps", A::kMean, 30, &paper::Navigation::velocity},
        {"velocity_vs_none_mean", A::kVsNoneMean, 100},
        {"velocity_vs_none_min", A::kVsNoneMin, 110}}},
      {"under_object_s",
       "s",
       "time the robot disk overlapped an object top",
       K::kReal,
       [](R r) { return r.time_under_objects; },
       nullptr,
       {}},
      {"under_object_share",
       "",
       "under_object_s / duration_s",
       K::kReal,
       [](R r) { return r.share_under_objects; },
       nullptr,
       {{"under_object_share", A::kMean, 60}}},
      {"collisions",
       "",
       "contacts of the robot disk with a leg or a wall (an episode ends at "
       "its first)",
       K::kInteger,
       [](R r) { return static_cast<double>(r.collisions); },
       nullptr,
       {{"collisions", A::kSum, 50}}},
      {"min_clearance_m",
       "m",
       "smallest distance from the robot disk to a leg or a wall (tops do not count)",
       K::kReal,
       [](R r) { return r.min_clearance; },
       nullptr,
       {{"min_clearance_m", A::kMin, 70}}},
      {"cycle_ms_mean",
       "ms",
       "mean wall time of a control cycle",
       K::kReal,
       [](R r) { return r.compute_mean_ms; },
       nullptr,
       {},
       true},
      {"cycle_ms_p95",
       "ms",
       "95th percentile of the control cycle's wall time",
       K::kReal,
       [](R r) { return r.compute_p95_ms; },
       nullptr,
       {{"cycle_ms_p95", A::kMean, 130}},
       true},
  };
  return metrics;
}

const std::vector<std::string>& EpisodeColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = {"map", "path", "agent", "seed"};
    for (const auto& m : EpisodeMetrics()) c.push_back(m.column);
    return c;
  }();
  return columns;
}

void AddEpisodeCells(CsvWriter& csv, const std::string& map, const std::string& path,
                     const std::string& agent, unsigned long long seed, const EpisodeResult& r) {
  csv.Col(map).Col(path).Col(agent).Col(static_cast<long long>(seed));
  for (const auto& m : EpisodeMetrics()) {
    if (m.kind == Metric::Kind::kText)
      csv.Col(m.text(r));
    else if (m.kind == Metric::Kind::kInteger)
      csv.Col(static_cast<long long>(std::llround(m.value(r))));
    else
      csv.Col(m.value(r));
  }
}

const std::vector<TrajectoryColumn>& TrajectoryColumns() {
  using S = TrajectorySample;
  static const std::vector<TrajectoryColumn> columns = {
      {"t", "s", [](const S& s) { return s.t; }, [](S& s, double v) { s.t = v; }},
      {"x", "m", [](const S& s) { return s.pose.x; }, [](S& s, double v) { s.pose.x = v; }},
      {"y", "m", [](const S& s) { return s.pose.y; }, [](S& s, double v) { s.pose.y = v; }},
      {"theta", "rad", [](const S& s) { return s.pose.theta; },
       [](S& s, double v) { s.pose.theta = v; }},
      {"v", "m/s", [](const S& s) { return s.v; }, [](S& s, double v) { s.v = v; }},
      {"omega", "rad/s", [](const S& s) { return s.w; }, [](S& s, double v) { s.w = v; }},
      {"under_object", "0/1", [](const S& s) { return s.under_object ? 1.0 : 0.0; },
       [](S& s, double v) { s.under_object = v != 0.0; }, true},
      {"clearance", "m", [](const S& s) { return s.clearance; },
       [](S& s, double v) { s.clearance = v; }},
  };
  return columns;
}

std::string TrajectoryCsv(const std::vector<TrajectorySample>& trajectory) {
  std::vector<std::string> header;
  for (const auto& c : TrajectoryColumns()) header.push_back(c.name);
  CsvWriter csv(header);
  for (const auto& s : trajectory) {
    for (const auto& c : TrajectoryColumns()) {
      if (c.integer)
        csv.Col(static_cast<long long>(std::llround(c.get(s))));
      else
        csv.Col(c.get(s));
    }
    csv.EndRow();
  }
  return csv.str();
}

std::vector<TrajectorySample> ReadTrajectoryCsv(const std::string& text,
                                                const std::string& source) {
  const CsvTable t = ParseCsv(text, source);
  std::vector<int> index;
  for (const auto& c : TrajectoryColumns()) {
    const int i = t.Column(c.name);
    if (i < 0) throw ParseError(source, c.name, "", "trajectory column missing");
    index.push_back(i);
  }
  std::vector<TrajectorySample> out;
  out.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    TrajectorySample s;
    for (size_t k = 0; k < index.size(); ++k) {
      const std::string& cell = row[static_cast<size_t>(index[k])];
      TrajectoryColumns()[k].set(s, cell.empty() ? NAN : std::stod(cell));
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace imaginav::sim
