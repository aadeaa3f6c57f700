// Comparing two result folders: every CSV table cell by cell and every PGM image pixel by
// pixel, matched by relative path. Numbers compare within a tolerance per column (absolute,
// `abs`, or relative to the larger magnitude, `rel`; a value passes when within either);
// integer-looking cells (counts) and text compare exactly unless their column has a tolerance;
// columns can be ignored (the wall-clock cycle times by default). Images compare within a share
// of differing pixels (0 by default).
#pragma once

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
  std::map<std::string, Tolerance> columns;  // by column name (or metric row name)
  double pixel_share = 0.0;                  // allowed share of differing pixels
  // Defaults: cycle_ms_mean and cycle_ms_p95 (wall-clock, machine dependent) are ignored, as are
  // summary.md, run.yaml and the per-episode folder.
  static CompareOptions Defaults();
  // Loads a tolerance file over the defaults:
  //   numbers: {abs: 1e-6, rel: 1e-6}
  //   columns: {path_length_m: {abs: 0.01}, cycle_ms_p95: {ignore: true}}
  //   pixel_share: 0.001
  void LoadFile(const std::string& file);
};

struct CompareReport {
  int files_compared = 0;
  int differences = 0;             // cells, images or files beyond tolerance
  std::vector<std::string> lines;  // a human-readable report, one line per finding
};

CompareReport CompareFolders(const std::string& a, const std::string& b,
                             const CompareOptions& options);

}  // namespace imaginav::experiment
