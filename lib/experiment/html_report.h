// report.html: an experiment's results as one static page, readable offline and printable: no
// server, no network, no framework; a few lines of plain script sort the per-path table and
// check that every figure loaded (the result is the text of #report-status, which the browser
// test reads). The page is built from plain data, so it needs nothing from the report's internals.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace imaginav::experiment {

struct HtmlFigure {
  std::string file;     // relative to the experiment folder
  std::string caption;  // what it shows and on how many episodes
};

// One row of the per-path table: a map path and, per agent, the share of its seeds that reached
// the goal, the mean share of time under objects and the mean SPL.
struct HtmlPathRow {
  std::string map, path;
  std::vector<double> success, under, spl;  // per agent; NaN where the agent has no episode
};

// A failed or under-object episode of the gallery.
struct HtmlEpisode {
  std::string map, path, agent, seed, reason;
  double under_share = 0.0;
  int recoveries = 0, keepouts = 0, fallback_plans = 0;
  std::string figure;  // its own cropped figure, else the map's path figure (relative)
  bool own_figure = false;
  std::string files;  // the episode's row and trajectory files, relative to the folder
  std::string trajectory;
};

struct HtmlReportInput {
  std::string name;
  std::vector<std::string> facts;    // "revision: ...", "machine: ...", ... one line each
  std::vector<std::string> agents;   // the key table's columns
  std::vector<std::string> metrics;  // the key table's rows
  std::vector<std::vector<std::string>> cells;  // [metric][agent]: "mean [low, high]" or ""
  std::string cells_note;                 // what the intervals are, on how many paths and seeds
  std::vector<std::string> significance;  // sentences (Markdown inline code allowed)
  std::vector<HtmlFigure> figures;
  std::vector<HtmlPathRow> paths;
  std::vector<HtmlEpisode> gallery;
  std::string configuration;  // the resolved configuration (YAML)
  // Self-contained: per image file, the data: URI that replaces it (links to PDFs and scripts
  // are then left out: they would not travel with the page).
  std::map<std::string, std::string> inline_images;
};

std::string HtmlReport(const HtmlReportInput& in);

// compare.html (experiment/compare_report.h): two folders A and B.
struct HtmlComparePaired {
  std::string agent, metric;
  int episodes = 0, paths = 0;
  double mean = 0, low = 0, high = 0, p = 0;  // NaN where not defined
};
struct HtmlCompareInput {
  std::string a, b;                        // the folders
  std::vector<std::string> configuration;  // one line per difference; empty: the same
  std::vector<HtmlComparePaired> paired;
  std::vector<std::string> lines;  // the text report, every finding
  int differences = 0, files_compared = 0;
  std::vector<HtmlFigure> figures;
};
std::string HtmlComparePage(const HtmlCompareInput& in);

// Text as HTML: &, <, > and quotes escaped; `code` spans as <code>.
std::string HtmlText(const std::string& text);

}  // namespace imaginav::experiment
