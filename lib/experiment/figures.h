// The experiment's figures under figures/, drawn by gnuplot, each with its script and data
// beside it (core/gnuplot.h) so that a user can restyle it for a paper:
//   box_<metric>         the metric's distribution over the episodes, one box per agent, every
//                        episode a jittered point, the mean with its 95 % interval, n per agent
//   paths_<map>          every agent's trajectories over the map (OpenCV rasterises the map into
//                        paths_<map>_map.png), in metres, cropped to what was driven: the first
//                        seed bold with the agent's marker, the other seeds thin, start (named)
//                        and goal marks, the stretches driven under an object highlighted
//   imagination_<map>    the evaluation's panels for the map, a grid a column wide, with the
//                        robot, the pose and each panel's IoU, and the colour legend
// Each figure is NAME.png and NAME.pdf (vector), from NAME.gp. Agents have fixed colours from a
// colour-blind-safe palette and distinct markers (sim/figure.h).
#pragma once

#include <string>
#include <vector>

#include "core/io.h"
#include "experiment/config.h"
#include "sim/metrics.h"

namespace imaginav::experiment {

struct EpisodeRow;

// A number as the figures' data files write it (%.6g), and an agent's colour as "#rrggbb".
// Whether a metric value is drawn in a figure: finite and within +-1e12 (no metric of an episode
// comes near; a hand-edited 1e308 would overflow gnuplot's axis range). The tables keep every
// value; a figure leaves the others out.
bool Drawable(double v);
std::string FigureNumber(double v);
std::string AgentGnuplotColor(const std::string& agent);

// The line of paths_<map>.dat that says where its map image lies: "# map image FILE: origin X Y,
// pixel D m" (the centre of the bottom-left pixel in metres, the pixel's size), so that other
// tools (imaginav-compare --report) can draw over the same image.
std::string MapImageLine(const std::string& image, const Point2& origin, double pixel);

// A fixed sideways jitter in [-width/2, width/2] from an episode's key (its first cells: map,
// path, agent, seed): the same figure for the same episodes.
double EpisodeJitter(const std::vector<std::string>& key, double width);
// The axes of a box-plot figure of a metric: the two-line title, the metric's axis label, the
// box style and width, one x slot per label (1, 2, ...), and a y range around the values when
// they are one value everywhere (lo == hi).
std::string BoxAxes(const std::string& column, const std::string& subtitle,
                    const std::vector<std::string>& slots, double box_width, double lo, double hi);

struct AgentTrajectory {
  std::string agent, path;
  unsigned long long seed = 0;
  std::vector<sim::Cycle> samples;
};

struct StatsRow;

// The axis label of a metric column: words and the unit, e.g. "path length [m]".
std::string MetricAxisLabel(const std::string& column);

// Box plots over the episodes, with every episode as a jittered point, n per agent, and the
// mean with its path-clustered interval from `stats` (EpisodeStats).
void AddBoxPlots(OutputSet& out, const std::vector<std::string>& agents,
                 const std::vector<EpisodeRow>& rows, const std::vector<StatsRow>& stats);
void AddPathFigure(OutputSet& out, const world::Map& map, const std::vector<std::string>& agents,
                   const std::vector<AgentTrajectory>& trajectories);
// `panels`: the evaluation's figure row for the map (OpenCV), overlay colours as in
// imagination/figure.h.
void AddImaginationFigure(OutputSet& out, const std::string& map, const cv::Mat& panels,
                          const std::string& pose);

}  // namespace imaginav::experiment
