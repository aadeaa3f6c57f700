// The experiment's figures under figures/, drawn by gnuplot, each with its script and data
// beside it (core/gnuplot.h) so that a user can restyle it for a paper:
//   box_<metric>         the metric's distribution over the episodes, one box per agent
//   paths_<map>          every agent's trajectories of the first seed over the map (OpenCV
//                        rasterises the map into paths_<map>_map.png), in metres, with start and
//                        goal marks and the stretches driven under an object
//   imagination_<map>    the evaluation's panels for the map with the colour legend
#pragma once

#include <string>
#include <vector>

#include "core/io.h"
#include "experiment/config.h"
#include "sim/metrics.h"

namespace imaginav::experiment {

struct EpisodeRow;

// The metrics that get a box plot.
const std::vector<std::string>& BoxPlotMetrics();

struct AgentTrajectory {
  std::string agent, path;
  unsigned long long seed = 0;
  std::vector<sim::TrajectorySample> samples;
};

void AddBoxPlots(OutputSet& out, const std::vector<std::string>& agents,
                 const std::vector<EpisodeRow>& rows);
void AddPathFigure(OutputSet& out, const world::Map& map, const std::vector<std::string>& agents,
                   const std::vector<AgentTrajectory>& trajectories);
// `panels`: the evaluation's figure row for the map (OpenCV), overlay colours as in
// imagination/figure.h.
void AddImaginationFigure(OutputSet& out, const std::string& map, const cv::Mat& panels);

}  // namespace imaginav::experiment
