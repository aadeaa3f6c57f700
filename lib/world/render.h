// Drawing maps for people: a View maps a box of the map frame to image pixels (y up on screen),
// and the helpers draw shapes, the whole map and its paths with OpenCV.
#pragma once

#include <opencv2/core.hpp>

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

void DrawShape(cv::Mat& img, const View& view, const Shape& shape, const cv::Scalar& color,
               bool filled = true);
// Walls, tops (by class), legs; paths with start and goals when `paths` is set.
cv::Mat RenderMap(const Map& map, const View& view, bool paths);

}  // namespace imaginav::world
