// Figures of imaginations: one row of labelled panels, as in the paper's Fig. 7 (ground truth,
// laser scan, semantic scan, mask, raw imagination, result).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/grid2d.h"

namespace imaginav::imagination {

// The colours (BGR) of an imagination over its truth: imagined and true, imagined only (false
// positive), true only (missed); the rest is white.
inline const cv::Vec3b kOverlayBoth{160, 40, 140}, kOverlayFalse{40, 40, 230},
    kOverlayMissed{240, 200, 150};

// Grey panels (row 0 = top of the grid): 0/1 grids as black on white, probabilities as grey.
cv::Mat MaskPanel(const Grid8& mask);
cv::Mat ProbabilityPanel(const GridF& p);
// Semantic labels coloured: unknown grey, free white, wall green, chair red, table blue.
cv::Mat LabelPanel(const Grid8& labels);
// Object and wall returns only, as the plain laser scan shows them (black on white).
cv::Mat ScanPanel(const Grid8& labels);

// Scales every panel by `scale` (nearest), titles it, and lays the panels out in one row.
cv::Mat FigureRow(const std::vector<std::pair<std::string, cv::Mat>>& panels, int scale = 4);
// The panels in rows of `columns`, each scaled (nearest) to a whole multiple of its cells near
// `panel_px` wide and titled; with the robot (a disc on the window's centre cell, where the
// egocentric windows put it, and a line along its map-frame heading) when `robot_theta` is
// finite.
cv::Mat FigureGrid(const std::vector<std::pair<std::string, cv::Mat>>& panels, int columns,
                   int panel_px, double robot_theta);
// Stacks rows of possibly different widths (padded white).
cv::Mat StackRows(const std::vector<cv::Mat>& rows);

}  // namespace imaginav::imagination
