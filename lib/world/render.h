// Drawing maps for people: a View maps a box of the map frame to image pixels (y up on screen),
// and the helpers draw shapes, the whole map and its paths with OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "world/map.h"

namespace imaginav::world {

struct View {
  Box2 box;  // map-frame region shown
  double pixels_per_meter = 40;

  int width() const;
  int height() const;
  cv::Point2d ToPixel(const Point2& p) const;
};

// Colours (BGR) shared by every rendering.
extern const cv::Scalar kWallColor, kLegColor, kTableTopColor, kChairTopColor, kTableHitColor,
    kChairHitColor, kWallHitColor, kBeamColor, kPathColor, kFreeColor;

// The marks every figure of the tools shares (the experiment's gnuplot figures use the same):
// a start is a black square, a goal an orange disc, the robot an orange circle with its heading.
extern const cv::Scalar kStartColor, kGoalColor, kRobotColor;

void DrawShape(cv::Mat& img, const View& view, const Shape& shape, const cv::Scalar& color,
               bool filled = true);
void DrawStart(cv::Mat& img, const View& view, const Point2& p);
void DrawGoal(cv::Mat& img, const View& view, const Point2& p);
void DrawRobot(cv::Mat& img, const View& view, const Pose2& pose, double radius);
// A scale bar in the bottom-left corner: 1, 2, 5 or 10 m, whichever is nearest a fifth of the
// width, labelled.
void DrawScaleBar(cv::Mat& img, const View& view);
// What a legend row shows: a filled box, a square (start), a disc (goal) or a line.
enum class LegendMark { kBox, kSquare, kDisc, kLine };
struct LegendRow {
  std::string label;
  cv::Scalar color;
  LegendMark mark = LegendMark::kBox;
};
// The image with a legend of the rows in a white panel to its right (nothing of the image is
// covered). List only what is drawn.
cv::Mat WithLegend(const cv::Mat& img, const std::vector<LegendRow>& rows);
// The legend rows of a map's own colours: wall, leg, table top, chair top, those the map has.
std::vector<LegendRow> MapLegend(const Map& map);
// Walls, tops (by class), legs; paths with start (labelled) and goals when `paths` is set.
cv::Mat RenderMap(const Map& map, const View& view, bool paths);

}  // namespace imaginav::world
