#include "experiment/report.h"

#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <thread>

#include "core/io.h"
#include "core/paper.h"
#include "core/version.h"
#include "experiment/figures.h"
#include "experiment/html_report.h"
#include "experiment/stats.h"
#include "sim/figure.h"
#include "sim/metrics.h"

namespace imaginav::experiment {

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double EpisodeRow::Get(const std::string& column) const {
  const auto& c = sim::EpisodeColumns();
  const size_t i = static_cast<size_t>(std::find(c.begin(), c.end(), column) - c.begin());
  const std::string& s = cells.at(i);
  return s.empty() ? NAN : std::stod(s);
}

const NavigationRow* NavigationTable::Find(const std::string& name) const {
  for (const auto& r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

std::string NavigationTable::Csv() const {
  std::vector<std::string> header = {"metric"};
  for (const auto& a : agents) header.push_back(a);
  for (const auto& a : paper_agents) header.push_back("paper:" + a);
  CsvWriter csv(header);
  for (const auto& r : rows) {
    csv.Col(r.name);
    for (double v : r.ours) std::isnan(v) ? csv.Col("") : csv.Col(v);
    for (double v : r.paper) std::isnan(v) ? csv.Col("") : csv.Col(v);
    csv.EndRow();
  }
  return csv.str();
}

namespace {

// One summary over one agent's episodes, accumulated in the order of the sorted rows.
struct Accumulator {
  double sum = 0, min = HUGE_VAL, ratio_sum = 0, ratio_max = 0, ratio_min = HUGE_VAL;
  int n = 0, pairs = 0;
  double Value(sim::Aggregate how) const {
    switch (how) {
      case sim::Aggregate::kMean:
        return sum / n;
      case sim::Aggregate::kSum:
        return sum;
      case sim::Aggregate::kMin:
        return min;
      case sim::Aggregate::kCount:
        return static_cast<double>(n);
      case sim::Aggregate::kVsNoneMean:
        return pairs ? ratio_sum / pairs : NAN;
      case sim::Aggregate::kVsNoneMax:
        return pairs ? ratio_max : NAN;
      case sim::Aggregate::kVsNoneMin:
        return pairs ? ratio_min : NAN;
    }
    return NAN;
  }
};

}  // namespace

NavigationTable SummariseEpisodes(const std::vector<std::string>& agents,
                                  const std::vector<EpisodeRow>& rows, bool paper_columns) {
  NavigationTable table;
  table.agents = agents;
  for (const auto& a : agents)
    if (paper_columns && paper::TableIII(a)) table.paper_agents.push_back(a);
  std::map<std::string, const EpisodeRow*> none_of;
  for (const auto& r : rows)
    if (r.cells[2] == "none") none_of[r.PairKey()] = &r;
  struct Entry {
    const sim::Metric* metric;
    const sim::Summary* summary;
  };
  std::vector<Entry> entries;
  for (const auto& m : sim::EpisodeMetrics())
    for (const auto& s : m.summaries) entries.push_back({&m, &s});
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.summary->order < b.summary->order;
  });
  for (const Entry& e : entries) {
    std::map<std::string, Accumulator> acc;
    for (const auto& r : rows) {
      Accumulator& a = acc[r.cells[2]];
      const double v = r.Get(e.metric->column);
      ++a.n;
      a.sum += v;
      a.min = std::min(a.min, v);
      const auto it = none_of.find(r.PairKey());
      if (it == none_of.end()) continue;
      const double base = it->second->Get(e.metric->column);
      if (!(base > 0)) continue;
      ++a.pairs;
      a.ratio_sum += v / base;
      a.ratio_max = std::max(a.ratio_max, v / base);
      a.ratio_min = std::min(a.ratio_min, v / base);
    }
    NavigationRow row{e.summary->row, {}, {}};
    for (const auto& a : agents) row.ours.push_back(acc[a].Value(e.summary->how));
    for (const auto& a : table.paper_agents)
      row.paper.push_back(e.summary->paper ? paper::TableIII(a)->*(e.summary->paper) : NAN);
    table.rows.push_back(std::move(row));
  }
  return table;
}

namespace {

std::string Fmt(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Machine() {
  utsname u{};
  uname(&u);
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(std::thread::hardware_concurrency()) + " cores";
}

struct Finished {
  std::vector<EpisodeRow> rows;  // sorted by map, path, agent, seed
  size_t missing = 0;            // episodes without a finished file
  // Per map, every trajectory in the schedule's order.
  std::map<std::string, std::vector<AgentTrajectory>> trajectories;
};

Finished ReadFinished(const ExperimentConfig& config, const Schedule& schedule) {
  Finished f;
  for (const ScheduledEpisode& e : schedule.episodes) {
    EpisodeRow row;
    if (!EpisodeDone(e, &row.cells)) {
      RequireNotForeign(e);
      ++f.missing;  // a report-only run over unfinished episodes
      continue;
    }
    row.row_file = e.row_file;
    row.trajectory_file = e.trajectory_file;
    f.rows.push_back(std::move(row));
    f.trajectories[config.maps[e.spec.map].name()].push_back(
        {e.spec.agent, e.spec.path, e.spec.seed,
         sim::ReadTrajectoryCsv(ReadFile(e.trajectory_file), e.trajectory_file)});
  }
  std::sort(f.rows.begin(), f.rows.end(), [](const EpisodeRow& a, const EpisodeRow& b) {
    return a.cells < b.cells;  // map, path, agent, seed come first
  });
  return f;
}

std::string EpisodesCsv(const std::vector<EpisodeRow>& rows) {
  CsvWriter csv(sim::EpisodeColumns());
  for (const auto& r : rows) {
    for (const auto& c : r.cells) csv.Col(c);
    csv.EndRow();
  }
  return csv.str();
}

// The report's gallery: the episodes that failed or drove under an object; the first
// kGalleryCrops of them (in map, path, agent, seed order) each with a figure of its own.
bool InGallery(const EpisodeRow& r) {
  return !(r.Get("success") > 0.5 && !(r.Get("under_object_share") > 0));
}
constexpr size_t kGalleryCrops = 60;
std::string CropFile(const EpisodeRow& r) {
  return "figures/episode_" + r.cells[0] + "__" + r.cells[1] + "__" + r.cells[2] + "__" +
         r.cells[3] + ".png";
}

void AddGalleryCrops(OutputSet& out, const ExperimentConfig& config, const Finished& f) {
  size_t added = 0;
  for (const auto& r : f.rows) {
    if (!InGallery(r) || added == kGalleryCrops) continue;
    for (size_t m = 0; m < config.maps.size(); ++m) {
      if (config.maps[m].name() != r.cells[0]) continue;
      const world::MapPath* path = config.maps[m].FindPath(r.cells[1]);
      const auto it = f.trajectories.find(r.cells[0]);
      if (!path || it == f.trajectories.end()) break;
      for (const auto& t : it->second)
        if (t.agent == r.cells[2] && t.path == r.cells[1] && std::to_string(t.seed) == r.cells[3]) {
          const std::string caption = r.cells[0] + " " + r.cells[1] + ", " + r.cells[2] +
                                      ", seed " + r.cells[3] + ": " + r.cells[5];
          out.Add(CropFile(r),
                  EncodePng(sim::EpisodeCrop(config.maps[m], *path, t.samples, caption)));
          ++added;
          break;
        }
      break;
    }
  }
}

void AddFigures(OutputSet& out, const ExperimentConfig& config, const Finished& f,
                const imagination::Evaluation* evaluation, const std::vector<StatsRow>& stats) {
  AddBoxPlots(out, config.agents, f.rows, stats);
  static const std::vector<AgentTrajectory> kNone;
  for (const auto& m : config.maps) {
    const auto it = f.trajectories.find(m.name());
    AddPathFigure(out, m, config.agents, it == f.trajectories.end() ? kNone : it->second);
  }
  AddGalleryCrops(out, config, f);
  if (evaluation)
    for (size_t i = 0; i < config.maps.size() && i < evaluation->per_map.size(); ++i)
      AddImaginationFigure(out, config.maps[i].name(), evaluation->per_map[i],
                           i < evaluation->per_map_pose.size() ? evaluation->per_map_pose[i] : "");
}

// The rows of table_navigation.csv that count (sums of counts, the episodes): integers.
bool CountRow(const std::string& row) {
  if (row == "episodes") return true;
  for (const auto& m : sim::EpisodeMetrics())
    for (const auto& s : m.summaries)
      if (s.row == row && s.how == sim::Aggregate::kSum) return true;
  return false;
}

std::string MarkdownTable(const NavigationTable& t) {
  std::string md = "|metric|";
  for (const auto& a : t.agents) md += a + "|";
  for (const auto& a : t.paper_agents) md += "paper:" + a + "|";
  md += "\n|---|";
  for (size_t i = 0; i < t.agents.size() + t.paper_agents.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& r : t.rows) {
    md += "|" + r.name + "|";
    const bool count = CountRow(r.name);
    for (double v : r.ours) md += (count && v == std::round(v) ? Fmt(v, 0) : Fmt(v, 3)) + "|";
    for (double v : r.paper) md += Fmt(v, 2) + "|";
    md += "\n";
  }
  return md;
}

// How the rows of table_navigation.csv aggregate, in words (not every row is a mean).
std::string AggregateWords() {
  std::vector<std::string> sums, mins;
  for (const auto& m : sim::EpisodeMetrics())
    for (const auto& s : m.summaries) {
      if (s.how == sim::Aggregate::kSum) sums.push_back(s.row);
      if (s.how == sim::Aggregate::kMin) mins.push_back(s.row);
    }
  auto join = [](const std::vector<std::string>& v) {
    std::string t;
    for (size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + v[i];
    return t;
  };
  return join(sums) + " are sums, " + join(mins) +
         " the minimum, episodes a count, the *_vs_none_* rows ratios to `none` on the same map, "
         "path and seed, every other row a mean";
}

std::string NavigationWords(const NavigationTable& t) {
  auto at = [&](const std::string& row, size_t i) {
    const NavigationRow* r = t.Find(row);
    return r ? r->ours[i] : NAN;
  };
  const bool has_none = std::find(t.agents.begin(), t.agents.end(), "none") != t.agents.end();
  std::string p;
  for (size_t i = 0; i < t.agents.size(); ++i) {
    const std::string& a = t.agents[i];
    p += "`" + a + "` completed " + Fmt(100.0 * at("success_rate", i), 0) + " % of its paths, " +
         "spent " + Fmt(100.0 * at("under_object_share", i), 1) + " % of its time under objects";
    if (has_none && a != "none" && !std::isnan(at("length_vs_none_mean", i)))
      p += ", drove " + Fmt(at("length_vs_none_mean", i), 2) +
           "x the distance of `none` (at most " + Fmt(at("length_vs_none_max", i), 2) + "x) at " +
           Fmt(at("velocity_vs_none_mean", i), 2) + "x its average velocity (at least " +
           Fmt(at("velocity_vs_none_min", i), 2) + "x)";
    p += ". ";
  }
  return "What the numbers show: " + p +
         "The paper's robot stopped while its network ran, so its durations and velocities are "
         "not comparable with these, which use simulated time only.\n\n";
}

const StatsRow* FindStats(const std::vector<StatsRow>& stats, const std::string& metric,
                          const std::string& agent, const std::string& vs) {
  for (const auto& r : stats)
    if (r.metric == metric && r.agent == agent && r.vs == vs) return &r;
  return nullptr;
}

std::string PValue(double p) {
  if (std::isnan(p)) return "n/a";
  if (p < 0.001) return "< 0.001";
  return Fmt(p, 3);
}

// In words, which paired differences against `none` and `oracle` are significant at 0.05
// (Wilcoxon signed-rank on the per-path means, two-sided, uncorrected): one sentence per agent
// and baseline.
std::vector<std::string> Significance(const ExperimentConfig& config,
                                      const std::vector<StatsRow>& stats) {
  std::vector<std::string> sentences;
  for (const char* vs : {"none", "oracle"}) {
    for (const auto& a : config.agents) {
      if (a == vs) continue;
      std::vector<std::string> sig, not_sig;
      for (const auto& m : sim::KeyMetrics()) {
        const StatsRow* r = FindStats(stats, m, a, vs);
        if (!r || r->n == 0) continue;
        if (r->test.p < 0.05)
          sig.push_back(m + " (" + (r->mean > 0 ? "+" : "") + Fmt(r->mean, 3) + ", p " +
                        PValue(r->test.p) + ")");
        else
          not_sig.push_back(
              m + (std::isnan(r->test.p) ? " (no difference)" : " (p " + PValue(r->test.p) + ")"));
      }
      if (sig.empty() && not_sig.empty()) continue;
      auto join = [](const std::vector<std::string>& v) {
        std::string t;
        for (size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + v[i];
        return t.empty() ? std::string("no metric") : t;
      };
      sentences.push_back("`" + a + "` against `" + vs + "`: significant in " + join(sig) +
                          "; not significant in " + join(not_sig) + ".");
    }
  }
  return sentences;
}

// Means with their 95 % path-clustered bootstrap intervals, and in words which paired
// differences against `none` and `oracle` are significant at 0.05 (Wilcoxon signed-rank on the
// per-path means, two-sided, uncorrected).
std::string StatsSection(const ExperimentConfig& config, const std::vector<StatsRow>& stats) {
  int paths = 0, episodes = 0;
  for (const auto& r : stats)
    if (r.metric == "success" && r.vs.empty()) {
      paths = std::max(paths, r.paths);
      episodes = std::max(episodes, r.n);
    }
  const size_t seeds = config.seeds.size();
  std::string md =
      "Means with 95 % confidence intervals by a cluster bootstrap over paths (the seeds of a "
      "path are resampled together: they share the room, the start and the goal). Each agent's "
      "figures rest on " +
      std::to_string(paths) + " paths x " + std::to_string(seeds) + " seed" +
      (seeds == 1 ? "" : "s") + " = " + std::to_string(episodes) +
      " episodes (stats.csv has every metric, the standard deviations, the counts and the "
      "paired tests). Every row is a mean over episodes: min_clearance_m the mean of each "
      "episode's minimum clearance, where the table above gives the smallest:\n\n|metric|";
  for (const auto& a : config.agents) md += a + "|";
  md += "\n|---|";
  for (size_t i = 0; i < config.agents.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& m : sim::KeyMetrics()) {
    md += "|" + m + "|";
    for (const auto& a : config.agents) {
      const StatsRow* r = FindStats(stats, m, a, "");
      md += r && r->n > 0
                ? Fmt(r->mean, 3) + " [" + Fmt(r->ci_low, 3) + ", " + Fmt(r->ci_high, 3) + "]"
                : std::string();
      md += "|";
    }
    md += "\n";
  }
  std::string words;
  for (const auto& sentence : Significance(config, stats)) words += "- " + sentence + "\n";
  if (!words.empty())
    md +=
        "\nWhich paired differences (agent minus baseline, episode by episode of the same map, "
        "path and seed, averaged per path) are significant at p < 0.05 by Wilcoxon's "
        "signed-rank test on the " +
        std::to_string(paths) +
        " per-path means (two-sided, not corrected for the many comparisons; mean differences "
        "in brackets):\n\n" +
        words;
  return md + "\n";
}

// The paths whose seeds disagree on an outcome: success, or any time under objects. Those are
// where one seed's episode is not the path's result.
std::string SeedSpreadSection(const ExperimentConfig& config, const std::vector<EpisodeRow>& rows) {
  if (config.seeds.size() < 2) return "";
  // agent -> path -> seed -> (success, under)
  std::map<std::string, std::map<std::string, std::map<std::string, std::pair<int, int>>>> by;
  for (const auto& r : rows)
    by[r.cells[2]][r.PathKey()][r.cells[3]] = {r.Get("success") > 0.5 ? 1 : 0,
                                               r.Get("under_object_share") > 0 ? 1 : 0};
  std::string lines;
  int count = 0;
  for (const auto& a : config.agents)
    for (const auto& [path, seeds] : by[a]) {
      int success = 0, under = 0;
      std::string values;
      for (const auto& [seed, v] : seeds) {
        success += v.first;
        under += v.second;
      }
      const int n = static_cast<int>(seeds.size());
      const bool split_success = success > 0 && success<n, split_under = under> 0 && under < n;
      if (!split_success && !split_under) continue;
      ++count;
      for (const auto& [seed, v] : seeds)
        values += (values.empty() ? "" : ", ") + std::string("seed ") + seed + ": " +
                  (v.first ? "reached" : "failed") + (v.second ? ", under objects" : "");
      lines += "- `" + a + "` " + path + " (" + values + ")\n";
    }
  if (count == 0)
    return "Every path gives the same success and the same under-object outcome on all its "
           "seeds, for every agent.\n\n";
  return "Paths whose seeds disagree on success or on any time under objects (" +
         std::to_string(count) + "):\n\n" + lines + "\n";
}

std::string ImaginationSection(const ExperimentConfig& config, const std::string& table_csv) {
  const CsvTable t = ParseCsv(table_csv, "table_imagination.csv");
  std::string md =
      "Imagination (the paper's Table II and more; " +
      std::string(config.OnPaperMaps()
                      ? "`paper:` columns are the paper's pixel counts over its three scenarios, "
                        "ours are over "
                      : "not the paper's maps, so no `paper:` columns; ours are over ") +
      std::to_string(config.evaluation.samples) + " seeded poses per map):\n\n|";
  for (const auto& h : t.header) md += h + "|";
  md += "\n|";
  for (size_t i = 0; i < t.header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& r : t.rows) {
    md += "|" + r[0] + "|";
    // Counts and radii as the integers they are; -1 (a radius that does not apply) as "-".
    for (size_t i = 1; i < r.size(); ++i) {
      const bool integer =
          !r[i].empty() && r[i].find_first_not_of("-0123456789") == std::string::npos;
      md += (r[i].empty()   ? ""
             : r[i] == "-1" ? "-"
             : integer      ? r[i]
                            : Fmt(std::stod(r[i]), 3)) +
            "|";
    }
    md += "\n";
  }
  return md +
         "\nWhat the numbers show: `in_object_share` is the share of imagined pixels that lie "
         "inside an object (the paper's in-object / imagination pixels); `iou_own` compares "
         "each model with the truth it was trained on; the `dilate` columns are the baseline "
         "at the radius of their `dilate_radius_px` row (chosen on maps/dev unless the "
         "evaluation chose it on these maps) and `none` is the laser's hits alone.\n\n";
}

std::string Summary(const ExperimentConfig& config, const NavigationTable& nav,
                    const std::vector<EpisodeRow>& episode_rows, size_t missing,
                    const imagination::Evaluation* evaluation,
                    const std::vector<StatsRow>& episode_stats, const ReportStats& stats) {
  const size_t rows = episode_rows.size();
  const double wall_s = SteadySeconds() - stats.start_s;
  std::string md = "# Experiment " + config.name + "\n\n";
  if (missing > 0)
    md += "**Incomplete: " + std::to_string(missing) + " of " + std::to_string(stats.total) +
          " episodes have not finished; the tables cover the " + std::to_string(rows) +
          " that have.**\n\n";
  md += "Navigation (the paper's Table III and more, over " +
        std::to_string(rows / std::max<size_t>(1, config.agents.size())) +
        " episodes per agent: " + AggregateWords() +
        (config.OnPaperMaps() ? "; `paper:` columns are the paper's values"
                              : "; no `paper:` columns: these are not the paper's maps") +
        "):\n\n" + MarkdownTable(nav) + "\n" + NavigationWords(nav) +
        StatsSection(config, episode_stats) + SeedSpreadSection(config, episode_rows);
  if (evaluation) md += ImaginationSection(config, evaluation->table_csv);
  md +=
      "Figures (figures/; report.html shows each with its caption, a per-path table and the "
      "failed and under-object episodes): the box plots `box_<metric>.png` of ";
  const std::vector<std::string> boxes = sim::BoxPlotMetrics();
  for (size_t i = 0; i < boxes.size(); ++i) md += (i ? ", " : "") + boxes[i];
  md += "; every agent's trajectories per map, `paths_<map>.png`";
  if (evaluation) md += "; the imagination windows per map, `imagination_<map>.png`";
  md += ".\n\n";
  md += "Configuration (resolved):\n\n```yaml\n" + config.ResolvedText() + "```\n\n";
  md += "Git revision: " + std::string(GitRevision()) + "  \nMachine: " + Machine() +
        "  \nEpisodes: " + std::to_string(stats.total) + " (" + std::to_string(stats.ran) +
        " run now, " + std::to_string(stats.skipped) + " from an earlier run), " +
        std::to_string(stats.jobs) + " at a time  \nWall time of this run: " + Fmt(wall_s, 1) +
        " s\n";
  return md;
}

// report.html's content: the summary's facts and key table, every figure the set holds with
// a caption, the per-path table and the gallery of failed and under-object episodes.
HtmlReportInput HtmlInput(const ExperimentConfig& config, const Finished& f,
                          const std::vector<StatsRow>& episode_stats, const OutputSet& out,
                          const ReportStats& stats) {
  namespace fs = std::filesystem;
  HtmlReportInput in;
  in.name = config.name;
  const size_t seeds = config.seeds.size();
  const size_t per_agent = f.rows.size() / std::max<size_t>(1, config.agents.size());
  if (f.missing > 0)
    in.facts.push_back("Incomplete: " + std::to_string(f.missing) + " of " +
                       std::to_string(stats.total) + " episodes have not finished");
  in.facts.push_back("revision " + std::string(GitRevision()) + ", machine " + Machine());
  in.facts.push_back(std::to_string(stats.total) + " episodes (" + std::to_string(stats.ran) +
                     " run now, " + std::to_string(stats.skipped) + " from an earlier run), " +
                     std::to_string(stats.jobs) + " at a time; wall time of this run " +
                     Fmt(SteadySeconds() - stats.start_s, 1) + " s");
  in.facts.push_back(std::to_string(config.maps.size()) + " maps, " +
                     std::to_string(config.agents.size()) + " agents, " + std::to_string(seeds) +
                     " seed" + (seeds == 1 ? "" : "s") +
                     "; the tables: `table_navigation.csv`, `stats.csv`, `episodes.csv`, "
                     "`summary.md`");
  in.agents = config.agents;
  int paths = 0;
  for (const auto& r : episode_stats)
    if (r.metric == "success" && r.vs.empty()) paths = std::max(paths, r.paths);
  in.cells_note =
      "Means with 95 % intervals by a cluster bootstrap over paths (the seeds of a "
      "path resampled together), on " +
      std::to_string(paths) + " paths x " + std::to_string(seeds) + " seed" +
      (seeds == 1 ? "" : "s") + " per agent.";
  for (const auto& m : sim::KeyMetrics()) {
    in.metrics.push_back(m);
    std::vector<std::string> row;
    for (const auto& a : config.agents) {
      const StatsRow* r = FindStats(episode_stats, m, a, "");
      row.push_back(r && r->n > 0 ? Fmt(r->mean, 3) + " [" + Fmt(r->ci_low, 3) + ", " +
                                        Fmt(r->ci_high, 3) + "]"
                                  : std::string());
    }
    in.cells.push_back(std::move(row));
  }
  in.significance = Significance(config, episode_stats);

  // The paths first, then the imagination, then the box plots.
  for (const auto& m : config.maps) {
    const std::string file = "figures/paths_" + m.name() + ".png";
    if (out.Has(file))
      in.figures.push_back(
          {file, "Every agent's trajectories on " + m.name() + " (the first seed of " +
                     std::to_string(seeds) +
                     "), with start and goal marks and the stretches driven under an object"});
    const std::string imagination = "figures/imagination_" + m.name() + ".png";
    if (out.Has(imagination))
      in.figures.push_back({imagination, "The evaluation's imagination windows on " + m.name() +
                                             ", one per model, over the true footprints"});
  }
  for (const auto& m : sim::BoxPlotMetrics()) {
    const std::string file = "figures/box_" + m + ".png";
    if (out.Has(file))
      in.figures.push_back({file, "`" + m + "` over each agent's " + std::to_string(per_agent) +
                                      " episodes, one box per agent (points only below 5)"});
  }

  // Per path: rows are sorted by map, path, agent, seed.
  std::map<std::string, size_t> column;
  for (size_t a = 0; a < config.agents.size(); ++a) column[config.agents[a]] = a;
  for (size_t i = 0; i < f.rows.size();) {
    const std::string key = f.rows[i].PathKey();
    HtmlPathRow p{f.rows[i].cells[0], f.rows[i].cells[1], {}, {}, {}};
    const size_t n = config.agents.size();
    std::vector<double> succ(n, 0), under(n, 0), spl(n, 0), count(n, 0);
    for (; i < f.rows.size() && f.rows[i].PathKey() == key; ++i) {
      const auto it = column.find(f.rows[i].cells[2]);
      if (it == column.end()) continue;
      succ[it->second] += f.rows[i].Get("success");
      under[it->second] += f.rows[i].Get("under_object_share");
      spl[it->second] += f.rows[i].Get("spl");
      count[it->second] += 1;
    }
    for (size_t a = 0; a < n; ++a) {
      p.success.push_back(count[a] > 0 ? succ[a] / count[a] : NAN);
      p.under.push_back(count[a] > 0 ? under[a] / count[a] : NAN);
      p.spl.push_back(count[a] > 0 ? spl[a] / count[a] : NAN);
    }
    in.paths.push_back(std::move(p));
  }

  std::error_code ec;
  auto relative = [&](const std::string& file) {
    const fs::path r = fs::relative(file, out.dir(), ec);
    return ec ? file : r.generic_string();
  };
  for (const auto& r : f.rows) {
    if (!InGallery(r)) continue;
    HtmlEpisode e;
    e.map = r.cells[0];
    e.path = r.cells[1];
    e.agent = r.cells[2];
    e.seed = r.cells[3];
    e.reason = r.cells[5];
    e.under_share = r.Get("under_object_share");
    e.recoveries = static_cast<int>(r.Get("recoveries"));
    e.keepouts = static_cast<int>(r.Get("keepouts"));
    e.fallback_plans = static_cast<int>(r.Get("fallback_plans"));
    e.figure = out.Has(CropFile(r)) ? CropFile(r) : "figures/paths_" + e.map + ".png";
    e.own_figure = out.Has(CropFile(r));
    e.files = relative(r.row_file);
    e.trajectory = relative(r.trajectory_file);
    in.gallery.push_back(std::move(e));
  }
  in.configuration = config.ResolvedText();
  return in;
}

// A report's files that an earlier report wrote and this one did not (figures of a map or a
// metric no longer in the experiment, the OpenCV figures of earlier versions): figures/ belongs
// to the report, and at the top level only names a report writes are touched.
void RemoveStaleReportFiles(const OutputSet& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir(out.dir());
  auto stale = [&](const fs::path& p) {
    const std::string rel = fs::relative(p, dir, ec).generic_string();
    return !out.Has(rel) && !IsStaleTemporary(p.filename().string()) &&
           p.filename().string()[0] != '.';
  };
  if (fs::is_directory(dir / "figures", ec))
    for (const auto& e : fs::directory_iterator(dir / "figures", ec))
      if (e.is_regular_file(ec) && stale(e.path())) fs::remove(e.path(), ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec)) continue;
    const std::string n = e.path().filename().string();
    const std::string ext = e.path().extension().string();
    const bool old_figure =
        (n.rfind("trajectories_", 0) == 0 || n.rfind("imagination_", 0) == 0) && ext == ".png";
    const bool table = (n.rfind("table_", 0) == 0 && ext == ".csv") || n == "stats.csv";
    const bool report_name = old_figure || table;
    if (report_name && stale(e.path())) fs::remove(e.path(), ec);
  }
}

}  // namespace

void WriteReport(const ExperimentConfig& config, const Schedule& schedule,
                 const std::string& out_dir, const imagination::Evaluation* evaluation,
                 const ReportStats& stats) {
  const Finished f = ReadFinished(config, schedule);
  const NavigationTable nav = SummariseEpisodes(config.agents, f.rows, config.OnPaperMaps());
  OutputSet out(out_dir);
  out.Add("episodes.csv", EpisodesCsv(f.rows));
  out.Add("table_navigation.csv", nav.Csv());
  const std::vector<StatsRow> episode_stats = EpisodeStats(config.agents, f.rows);
  out.Add("stats.csv", StatsCsv(episode_stats));
  if (evaluation) out.Add("table_imagination.csv", evaluation->table_csv);
  AddFigures(out, config, f, evaluation, episode_stats);
  out.Add("summary.md", Summary(config, nav, f.rows, f.missing, evaluation, episode_stats, stats));
  HtmlReportInput html = HtmlInput(config, f, episode_stats, out, stats);
  if (stats.self_contained) {  // every image inlined: one file to send
    auto inline_png = [&](const std::string& file) {
      if (const std::string* png = out.Get(file))
        html.inline_images[file] = "data:image/png;base64," + Base64(*png);
    };
    for (const auto& fig : html.figures) inline_png(fig.file);
    for (const auto& e : html.gallery) inline_png(e.figure);
  }
  out.Add("report.html", HtmlReport(html));
  if (!stats.run_yaml.empty()) out.Add("run.yaml", stats.run_yaml);
  out.Commit();  // one set: a kill between its renames leaves INCOMPLETE (core/io.h)
  RemoveStaleReportFiles(out);
}

}  // namespace imaginav::experiment
