// Comparing two result folders: every CSV table cell by cell and every PGM image pixel by
// pixel, matched by relative path. Rows are matched by their key, the leading columns among
// map, path, agent, seed, metric and vs (episodes.csv: map/path/agent/seed; stats.csv:
// metric/agent/vs; the tables: metric), so a row missing on one side is named by its key and the
// others still compare. A differing number is reported with B - A and its relative change, and
// each differing column gets a summary line (rows, largest |B - A|). Numbers compare within a
// tolerance per column (absolute, `abs`, or relative to the larger magnitude, `rel`; a value passes
// when within either); integer-looking cells (counts) and text compare exactly unless their column
// has a tolerance; columns can be ignored (the wall-clock cycle times by default). Images compare
// within a share of differing pixels (0 by default).
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace imaginav::experiment {

struct Tolerance {
  double abs = 0.0, rel = 0.0;
  bool ignore = false;
};

struct CompareOptions {
  Tolerance numbers{1e-9, 1e-9, false};      // default for non-integer numbers
  Tolerance counts{0, 0, false};             // default for integer cells: exact unless set
  std::map<std::string, Tolerance> columns;  // by column name (or metric row name)
  double pixel_share = 0.0;                  // allowed share of differing pixels
  // Defaults: the wall-clock columns (cycle_ms_*, imagination_ms_mean; machine dependent) are
  // ignored, as are summary.md, run.yaml, the figures and the per-episode folder; the
  // imagination table's pixel counts compare within rel 1e-4 and its shares and scores within
  // abs 0.001, so that a run on another CPU passes (its BLAS may flip a pixel of a million).
  static CompareOptions Defaults();
  // Loads a tolerance file over the defaults:
  //   numbers: {abs: 1e-6, rel: 1e-6}
  //   counts: {rel: 0.001}            (integer cells, e.g. pixel counts and collisions)
  //   columns: {path_length_m: {abs: 0.01}, cycle_ms_p95: {ignore: true}}
  //   pixel_share: 0.001
  void LoadFile(const std::string& file);
};

// Two experiment folders whose run.yaml record different network arithmetic (`precision`
// resolved to bf16 on one CPU, fp32 on another) cannot agree episode by episode for the model
// agents. Then the report's first line says so, and: episodes.csv, stats.csv and the navigation
// table compare exactly for the agents without a network (none, dilate, oracle); each stats.csv
// row of a model agent agrees when each run's mean lies within the other's 95 % interval; the
// imagination table compares within rel 0.01 / abs 0.005 where its tolerances are tighter.
// Before the cells, a report says what differs between the runs and what it does to each agent:
//   configuration  the code revisions and every line of the resolved configurations (run.yaml)
//                  that differs ("episode.timeout: 600 -> 300", "only in A: ...")
//   paired         per agent of both runs, over the episodes both ran (the same map, path and
//                  seed), the mean of B - A of the key metrics with a 95 % interval by a
//                  cluster bootstrap over paths, and Wilcoxon's p on the per-path means
struct PairedRow {
  std::string agent, metric;
  int episodes = 0, paths = 0;
  double mean = NAN, low = NAN, high = NAN, p = NAN;
};

struct CompareReport {
  std::vector<std::string> configuration;  // one line per difference; empty: the same
  std::vector<PairedRow> paired;
  std::string cross_precision;  // that first line, "" when the arithmetic is the same
  int files_compared = 0;
  int differences = 0;             // cells, images or files beyond tolerance
  std::vector<std::string> lines;  // a human-readable report, one line per finding
};

CompareReport CompareFolders(const std::string& a, const std::string& b,
                             const CompareOptions& options);

}  // namespace imaginav::experiment
