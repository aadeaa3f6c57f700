// Episode figures: trajectories over the map (tops shaded, legs), coloured where the robot was
// under an object, with the imagination slice and the global path.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/metrics.h"
#include "world/render.h"

namespace imaginav::sim {

// Colour of an agent in multi-agent figures (fixed per agent name, from a colour-blind-safe
// palette), and its marker (a gnuplot point type). The shipped agents each have their own;
// another name takes a colour and a marker derived from its characters.
cv::Scalar AgentColor(const std::string& agent);
int AgentMarker(const std::string& agent);

// Draws a trajectory in `color`; stretches under an object are drawn thicker in red.
void DrawTrajectory(cv::Mat& img, const world::View& view, const std::vector<Cycle>& trajectory,
                    const cv::Scalar& color);

// Blends occupied cells of `cells` (0/1, any lattice) into the image in `color`.
void DrawCells(cv::Mat& img, const world::View& view, const Grid8& cells, const cv::Scalar& color,
               double alpha);

// The title of an episode's figure: map, path and agent, the outcome in words (goal reached,
// collision, timeout, no path, stuck) with the simulated time, and the final pose, e.g.
// "scenario8 p1, oracle: timeout after 8.0 s; final pose (1.23, 4.56, 90 deg)".
std::string EpisodeTitle(const std::string& map, const std::string& path, const std::string& agent,
                         const EpisodeResult& r);

// One episode: its title (EpisodeTitle) above the map, the imagination slice at the end, the last
// global path, the start and goals (world/render.h marks), the trajectory (blue, red under
// objects), a legend and a scale.
cv::Mat EpisodeFigure(const world::Map& map, const world::MapPath& path, const EpisodeResult& r,
                      const std::string& agent = "");

// One episode's own stretch of its map: the trajectory (blue, red under objects), the start and
// the goals, cropped to them with a margin of `margin` metres, below a one-line `caption`. The
// report's gallery shows each failed or under-object episode so.
cv::Mat EpisodeCrop(const world::Map& map, const world::MapPath& path,
                    const std::vector<Cycle>& trajectory, const std::string& caption,
                    double margin = 1.0);

}  // namespace imaginav::sim
