// compare.html: two result folders side by side, as one static page (imaginav-compare --report
// DIR): the configuration diff, each agent's paired differences B - A with their intervals, the
// cell differences, the box plots of A and B side by side (from their episodes.csv), and per map
// the trajectories of A and B over one map (from their figures/paths_<map>.dat, drawn over A's
// map image). Every figure is a gnuplot figure (PNG, PDF, script and data) under DIR/figures.
#pragma once

#include <string>

#include "experiment/compare.h"

namespace imaginav::experiment {

// Writes DIR/compare.html and DIR/figures/ as one set (core/io.h's OutputSet). Throws IoError /
// ParseError naming the file when a folder's episodes.csv cannot be read.
void WriteCompareReport(const std::string& a, const std::string& b, const CompareReport& report,
                        const std::string& dir);

}  // namespace imaginav::experiment
