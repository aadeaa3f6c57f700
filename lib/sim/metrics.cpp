#include "sim/metrics.h"

#include <algorithm>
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
       {{"success_rate", A::kMean, 40}, {"episodes", A::kCount, 120}},
       false,
       {"success", 1, 0}},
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
        {"length_vs_none_max", A::kVsNoneMax, 90}},
       false,
       {"path length", 3, 1}},
      {"duration_s",
       "s",
       "simulated time until the episode ended",
       K::kReal,
       [](R r) { return r.duration; },
       nullptr,
       {{"duration_s", A::kMean, 20, &paper::Navigation::duration}},
       false,
       {"duration", 4, 2}},
      {"avg_velocity_mps",
       "m/s",
       "path_length_m / duration_s",
       K::kReal,
       [](R r) { return r.average_velocity; },
       nullptr,
       {{"avg_velocity_mps", A::kMean, 30, &paper::Navigation::velocity},
        {"velocity_vs_none_mean", A::kVsNoneMean, 100},
        {"velocity_vs_none_min", A::kVsNoneMin, 110}},
       false,
       {"average velocity", 0, 3}},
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
       {{"under_object_share", A::kMean, 60}},
       false,
       {"share of the time under an object", 5, 4}},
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
       "smallest distance from the robot disk to a leg or a wall (tops do not count); inf in a "
       "room with neither",
       K::kReal,
       [](R r) { return r.min_clearance; },
       nullptr,
       {{"min_clearance_m", A::kMin, 70}},
       false,
       {"smallest clearance to legs and walls", 6, 6}},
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
      {"fallback_s",
       "s",
       "time driven on a fallback plan, which crossed imagined cells at cost 252 because no "
       "path avoided them (the local costmap then leaves imagination out)",
       K::kReal,
       [](R r) { return r.fallback_time; },
       nullptr,
       {{"fallback_s", A::kMean, 140}},
       false,
       {"time on a fallback plan", 8, 10}},
      {"fallback_plans",
       "",
       "global plans that had to be fallback plans",
       K::kInteger,
       [](R r) { return static_cast<double>(r.fallback_plans); },
       nullptr,
       {{"fallback_plans", A::kSum, 150}}},
      {"recoveries",
       "",
       "recoveries: a second of turning in place after an infeasible command or a robot held by "
       "the safety filter",
       K::kInteger,
       [](R r) { return static_cast<double>(r.recoveries); },
       nullptr,
       {{"recoveries", A::kSum, 160}}},
      {"keepouts",
       "",
       "keep-out disks placed on the path ahead after a stall",
       K::kInteger,
       [](R r) { return static_cast<double>(r.keepouts); },
       nullptr,
       {{"keepouts", A::kSum, 170}}},
      {"replans",
       "",
       "global plans made",
       K::kInteger,
       [](R r) { return static_cast<double>(r.replans); },
       nullptr,
       {}},
      {"shortest_path_m",
       "m",
       "A* length from the start through the goals on the true footprints (walls, legs and "
       "tops, inflated like the global costmap, no cost weighting)",
       K::kReal,
       [](R r) { return r.shortest_path; },
       nullptr,
       {}},
      {"spl",
       "",
       "success weighted by path length: success * shortest_path_m / max(path_length_m, "
       "shortest_path_m)",
       K::kReal,
       [](R r) { return r.spl; },
       nullptr,
       {{"spl", A::kMean, 45}},
       false,
       {"SPL (success weighted by path length)", 2, 5}},
      {"safety_share_0.1",
       "",
       "share of time with clearance (min_clearance_m's distance) under 0.1 m (MRPB's safety)",
       K::kReal,
       [](R r) { return r.safety_share; },
       nullptr,
       {{"safety_share_0.1", A::kMean, 75}},
       false,
       {"share of the time within 0.1 m of legs or walls", 7, 7}},
      {"jerk_rms",
       "m/s^3",
       "root mean square of the commanded linear velocity's second derivative",
       K::kReal,
       [](R r) { return r.jerk_rms; },
       nullptr,
       {{"jerk_rms", A::kMean, 112}},
       false,
       {"jerk, root mean square", 0, 8}},
      {"curvature_mean",
       "1/m",
       "mean Menger curvature of positions at least 2 cm apart",
       K::kReal,
       [](R r) { return r.curvature_mean; },
       nullptr,
       {{"curvature_mean", A::kMean, 114}},
       false,
       {"mean curvature of the trajectory", 0, 9}},
      {"imagination_ms_mean",
       "ms",
       "mean wall time of one imagination (0 for agents that do not imagine)",
       K::kReal,
       [](R r) { return r.imagination_ms_mean; },
       nullptr,
       {},
       true},
  };
  return metrics;
}

namespace {

std::vector<std::string> ColumnsBy(int Presentation::*position) {
  std::vector<const Metric*> shown;
  for (const Metric& m : EpisodeMetrics())
    if (m.shown.*position > 0) shown.push_back(&m);
  std::sort(shown.begin(), shown.end(), [&](const Metric* a, const Metric* b) {
    return a->shown.*position < b->shown.*position;
  });
  std::vector<std::string> columns;
  columns.reserve(shown.size());
  for (const Metric* m : shown) columns.push_back(m->column);
  return columns;
}

}  // namespace

std::vector<std::string> KeyMetrics() { return ColumnsBy(&Presentation::key); }
std::vector<std::string> BoxPlotMetrics() { return ColumnsBy(&Presentation::box_plot); }

double Spl(bool success, double shortest, double driven) {
  if (!success || !(shortest > 0)) return 0.0;
  return shortest / std::max(driven, shortest);
}

double SafetyShare(const std::vector<Cycle>& t, double distance) {
  if (t.empty()) return 0.0;
  size_t close = 0;
  for (const auto& s : t) close += s.clearance < distance ? 1 : 0;
  return static_cast<double>(close) / static_cast<double>(t.size());
}

double JerkRms(const std::vector<Cycle>& t) {
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    const double h0 = t[i].t - t[i - 1].t, h1 = t[i + 1].t - t[i].t;
    if (!(h0 > 0) || !(h1 > 0)) continue;
    const double a0 = (t[i].v - t[i - 1].v) / h0, a1 = (t[i + 1].v - t[i].v) / h1;
    const double j = (a1 - a0) / (0.5 * (h0 + h1));
    sum += j * j;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

double CurvatureMean(const std::vector<Cycle>& t) {
  std::vector<Point2> p;
  for (const auto& s : t)
    if (p.empty() || (s.pose.position() - p.back()).norm() >= 0.02) p.push_back(s.pose.position());
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 1; i + 1 < p.size(); ++i) {
    const Point2 a = p[i] - p[i - 1], b = p[i + 1] - p[i], c = p[i + 1] - p[i - 1];
    const double cross = a.x() * b.y() - a.y() * b.x();  // twice the triangle's area
    sum += 2.0 * std::abs(cross) / (a.norm() * b.norm() * c.norm());
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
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
  using S = Cycle;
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

std::string TrajectoryCsv(const std::vector<Cycle>& trajectory) {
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

std::vector<Cycle> ReadTrajectoryCsv(const std::string& text, const std::string& source) {
  const CsvTable t = ParseCsv(text, source);
  std::vector<int> index;
  for (const auto& c : TrajectoryColumns()) {
    const int i = t.Column(c.name);
    if (i < 0) throw ParseError(source, c.name, "", "trajectory column missing");
    index.push_back(i);
  }
  std::vector<Cycle> out;
  out.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    Cycle s;
    for (size_t k = 0; k < index.size(); ++k) {
      const std::string& cell = row[static_cast<size_t>(index[k])];
      TrajectoryColumns()[k].set(s, cell.empty() ? NAN : std::stod(cell));
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace imaginav::sim
