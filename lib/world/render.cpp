#include "world/render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace imaginav::world {

const cv::Scalar kWallColor(60, 60, 60), kLegColor(0, 0, 0), kTableTopColor(230, 200, 160),
    kChairTopColor(170, 200, 240), kTableHitColor(200, 90, 0), kChairHitColor(0, 60, 220),
    kWallHitColor(90, 160, 0), kBeamColor(215, 215, 215), kPathColor(30, 160, 30),
    kFreeColor(255, 255, 255), kStartColor(0, 0, 0), kGoalColor(0, 128, 208),
    kRobotColor(0, 140, 255);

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
  for (const auto& p : map.paths()) {
    Point2 prev = p.start.position();
    for (const auto& g : p.goals) {
      cv::line(img, Fixed(view.ToPixel(prev)), Fixed(view.ToPixel(g)), kPathColor, 1, cv::LINE_AA,
               kShift);
      prev = g;
    }
    for (const auto& g : p.goals) DrawGoal(img, view, g);
    DrawStart(img, view, p.start.position());
    const cv::Point2d s = view.ToPixel(p.start.position());
    cv::putText(img, p.name, cv::Point(static_cast<int>(s.x) + 7, static_cast<int>(s.y) - 7),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kStartColor, 1, cv::LINE_AA);
  }
  return img;
}

void DrawStart(cv::Mat& img, const View& view, const Point2& p) {
  const cv::Point2d c = view.ToPixel(p);
  cv::rectangle(img, cv::Point(static_cast<int>(c.x) - 5, static_cast<int>(c.y) - 5),
                cv::Point(static_cast<int>(c.x) + 5, static_cast<int>(c.y) + 5), kStartColor,
                cv::FILLED);
}

void DrawGoal(cv::Mat& img, const View& view, const Point2& p) {
  cv::circle(img, Fixed(view.ToPixel(p)), static_cast<int>(6 * kScale), kGoalColor, -1, cv::LINE_AA,
             kShift);
}

void DrawRobot(cv::Mat& img, const View& view, const Pose2& pose, double radius) {
  const cv::Point2d c = view.ToPixel(pose.position());
  const int r = std::max(2, static_cast<int>(std::lround(radius * view.pixels_per_meter)));
  cv::circle(img, Fixed(c), r * static_cast<int>(kScale), kRobotColor, 2, cv::LINE_AA, kShift);
  const Point2 head =
      pose.position() + std::max(radius, 0.2) * Point2(std::cos(pose.theta), std::sin(pose.theta));
  cv::line(img, Fixed(c), Fixed(view.ToPixel(head)), kRobotColor, 2, cv::LINE_AA, kShift);
}

void DrawScaleBar(cv::Mat& img, const View& view) {
  const double ppm = view.pixels_per_meter;
  const double want = img.cols / 5.0 / ppm;  // [m]
  double metres = 1.0;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (std::abs(m - want) < std::abs(metres - want)) metres = m;
  const int len = static_cast<int>(std::lround(metres * ppm));
  const int x0 = 12, y0 = img.rows - 14;
  cv::rectangle(img, cv::Point(x0 - 6, y0 - 22), cv::Point(x0 + len + 6, y0 + 8),
                cv::Scalar(255, 255, 255), cv::FILLED);
  cv::line(img, cv::Point(x0, y0), cv::Point(x0 + len, y0), cv::Scalar(0, 0, 0), 3);
  for (const int x : {x0, x0 + len})
    cv::line(img, cv::Point(x, y0 - 5), cv::Point(x, y0 + 5), cv::Scalar(0, 0, 0), 2);
  char label[16];
  std::snprintf(label, sizeof label, "%g m", metres);
  cv::putText(img, label, cv::Point(x0, y0 - 9), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

cv::Mat WithLegend(const cv::Mat& img, const std::vector<LegendRow>& rows) {
  int width = 0;
  for (const auto& r : rows) {
    int base = 0;
    width =
        std::max(width, cv::getTextSize(r.label, cv::FONT_HERSHEY_SIMPLEX, 0.4, 1, &base).width);
  }
  const int row_h = 18, panel = width + 48;
  const int height = std::max(img.rows, 12 + row_h * static_cast<int>(rows.size()));
  cv::Mat out(height, img.cols + panel, img.type(), cv::Scalar(255, 255, 255));
  img.copyTo(out(cv::Rect(0, 0, img.cols, img.rows)));
  const int x = img.cols + 8;
  int y = 8;
  for (const auto& r : rows) {
    switch (r.mark) {
      case LegendMark::kBox:
        cv::rectangle(out, {x, y}, {x + 18, y + 12}, r.color, cv::FILLED);
        break;
      case LegendMark::kSquare:
        cv::rectangle(out, {x + 4, y + 1}, {x + 14, y + 11}, r.color, cv::FILLED);
        break;
      case LegendMark::kDisc:
        cv::circle(out, {x + 9, y + 6}, 6, r.color, -1, cv::LINE_AA);
        break;
      case LegendMark::kLine:
        cv::line(out, {x, y + 6}, {x + 18, y + 6}, r.color, 3, cv::LINE_AA);
        break;
    }
    cv::putText(out, r.label, {x + 26, y + 11}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
    y += row_h;
  }
  return out;
}

std::vector<LegendRow> MapLegend(const Map& map) {
  std::vector<LegendRow> rows;
  if (!map.walls().empty()) rows.push_back({"wall", kWallColor});
  if (!map.objects().empty()) rows.push_back({"leg (the laser sees it)", kLegColor});
  auto has = [&](ObjectClass c) {
    return std::any_of(map.objects().begin(), map.objects().end(),
                       [&](const auto& o) { return o.cls == c; });
  };
  if (has(ObjectClass::kTable)) rows.push_back({"table top (it does not)", kTableTopColor});
  if (has(ObjectClass::kChair)) rows.push_back({"chair top", kChairTopColor});
  return rows;
}

}  // namespace imaginav::world
