#include "world/render.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imaginav::world {

const cv::Scalar kWallColor(60, 60, 60), kLegColor(0, 0, 0), kTableTopColor(230, 200, 160),
    kChairTopColor(170, 200, 240), kTableHitColor(200, 90, 0), kChairHitColor(0, 60, 220),
    kWallHitColor(90, 160, 0), kBeamColor(215, 215, 215), kPathColor(30, 160, 30),
    kFreeColor(255, 255, 255);

namespace {
constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kScale = 1 << kShift;
cv::Point Fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}
}  // namespace

int View::width() const {
  return static_cast<int>(std::ceil((box.max.x() - box.min.x()) * pixels_per_meter));
}
int View::height() const {
  return static_cast<int>(std::ceil((box.max.y() - box.min.y()) * pixels_per_meter));
}
cv::Point2d View::ToPixel(const Point2& p) const {
  return {(p.x() - box.min.x()) * pixels_per_meter, (box.max.y() - p.y()) * pixels_per_meter};
}

void DrawShape(cv::Mat& img, const View& view, const Shape& shape, const cv::Scalar& color,
               bool filled) {
  if (shape.kind == Shape::Kind::kCircle) {
    const int r = static_cast<int>(std::lround(shape.radius * view.pixels_per_meter * kScale));
    cv::circle(img, Fixed(view.ToPixel(shape.center)), std::max(r, 1), color, filled ? -1 : 1,
               cv::LINE_AA, kShift);
    return;
  }
  std::vector<cv::Point> pts;
  for (const auto& v : shape.vertices) pts.push_back(Fixed(view.ToPixel(v)));
  if (filled)
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, color, cv::LINE_AA, kShift);
  else
    cv::polylines(img, std::vector<std::vector<cv::Point>>{pts}, true, color, 1, cv::LINE_AA,
                  kShift);
}

cv::Mat RenderMap(const Map& map, const View& view, bool paths) {
  cv::Mat img(view.height(), view.width(), CV_8UC3, kFreeColor);
  for (const auto& w : map.walls()) DrawShape(img, view, w, kWallColor);
  for (const auto& o : map.objects())
    for (const auto& s : o.top)
      DrawShape(img, view, s, o.cls == ObjectClass::kTable ? kTableTopColor : kChairTopColor);
  for (const auto& o : map.objects())
    for (const auto& s : o.legs) DrawShape(img, view, s, kLegColor);
  if (!paths) return img;
  const double ppm = view.pixels_per_meter;
  for (const auto& p : map.paths()) {
    Point2 prev = p.start.position();
    for (const auto& g : p.goals) {
      cv::line(img, Fixed(view.ToPixel(prev)), Fixed(view.ToPixel(g)), kPathColor, 1, cv::LINE_AA,
               kShift);
      cv::circle(img, Fixed(view.ToPixel(g)), static_cast<int>(0.15 * ppm * kScale), kPathColor, -1,
                 cv::LINE_AA, kShift);
      prev = g;
    }
    const cv::Point2d s = view.ToPixel(p.start.position());
    cv::circle(img, Fixed(s), static_cast<int>(0.15 * ppm * kScale), cv::Scalar(0, 0, 200), 2,
               cv::LINE_AA, kShift);
    cv::putText(img, p.name, cv::Point(static_cast<int>(s.x) + 6, static_cast<int>(s.y) - 6),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace imaginav::world
