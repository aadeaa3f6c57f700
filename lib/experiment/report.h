// The report of an experiment folder, built from its finished episode files alone (whether they
// ran now or in an earlier run):
//   episodes.csv           every episode row, sorted by map, path, agent, seed
//   table_navigation.csv   the paper's Table III and more, one column per agent, paper:<agent>;
//                          its rows are the summaries of sim::EpisodeMetrics()
//   table_imagination.csv  the paper's Table II and more, when an evaluation ran
//   trajectories_<map>.png every agent's trajectories (the paper's Fig. 8)
//   imagination_<map>.png  one window per model, imagination over the truth (Fig. 6)
//   summary.md
//   report.html            the same as one static page with every figure, a per-path table and
//                          a gallery of the failed and under-object episodes
#pragma once

#include <string>
#include <vector>

#include "experiment/config.h"
#include "experiment/schedule.h"
#include "imagination/evaluation.h"

namespace imaginav::experiment {

// One summary row of table_navigation.csv: our value per agent (NaN: none) and the paper's per
// agent of the paper (NaN where the paper has no such value).
struct NavigationRow {
  std::string name;
  std::vector<double> ours;   // per config agent
  std::vector<double> paper;  // per paper agent
};
struct NavigationTable {
  std::vector<std::string> agents, paper_agents;
  std::vector<NavigationRow> rows;
  const NavigationRow* Find(const std::string& name) const;
  std::string Csv() const;
};

// An episode row of episodes.csv (the columns of sim::EpisodeColumns()).
struct EpisodeRow {
  std::vector<std::string> cells;
  std::string row_file, trajectory_file;  // where the row was read from ("" when not from files)
  double Get(const std::string& column) const;  // NaN for an empty cell
  // map/path/seed: the episodes of two agents that are compared pairwise.
  std::string PairKey() const { return cells[0] + "/" + cells[1] + "/" + cells[3]; }
  // map/path: the episodes that are one piece of evidence (a path's seeds).
  std::string PathKey() const { return cells[0] + "/" + cells[1]; }
};

// Summarises episode rows per agent, as sim::EpisodeMetrics() says.
// `paper_columns`: the paper's Table III beside ours (only for experiments on the paper's maps).
NavigationTable SummariseEpisodes(const std::vector<std::string>& agents,
                                  const std::vector<EpisodeRow>& rows, bool paper_columns);

struct ReportStats {
  size_t total = 0, ran = 0, skipped = 0;
  int jobs = 1;
  double start_s = 0.0;         // steady-clock seconds at the run's start
  std::string run_yaml;         // the tool's run.yaml, committed with the results ("" for none)
  bool self_contained = false;  // report.html with its images inlined (one file to send)
};

// Writes every result file of the folder at once, from the schedule's finished episodes (see
// EpisodeDone: a file with another configuration's hash is not finished; a report-only run may
// have episodes missing, and summary.md says so).
void WriteReport(const ExperimentConfig& config, const Schedule& schedule,
                 const std::string& out_dir, const imagination::Evaluation* evaluation,
                 const ReportStats& stats);

double SteadySeconds();

}  // namespace imaginav::experiment
