#include "sensing/scene.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/robot.h"
#include "sensing/egocentric.h"
#include "world/render.h"

namespace imaginav::sensing {

cv::Mat RenderScene(const world::Map& map, const Scan& scan, double half_size,
                    double pixels_per_meter) {
  const Point2 c = scan.pose.position();
  world::View view{{c - Point2::Constant(half_size), c + Point2::Constant(half_size)},
                   pixels_per_meter};
  cv::Mat img = world::RenderMap(map, view, false);
  const cv::Point2d robot = view.ToPixel(c);
  for (const Beam& b : scan.beams) {
    if (b.range == -HUGE_VAL) continue;
    const double a = scan.pose.theta + b.angle;
    const double r = b.valid() ? b.range : scan.options.range_max;
    const cv::Point2d end = view.ToPixel(c + r * Point2(std::cos(a), std::sin(a)));
    cv::line(img, robot, end, world::kBeamColor, 1, cv::LINE_AA);
  }
  // Redraw legs over the beams so they stay visible, then the returns.
  for (const auto& o : map.objects())
    for (const auto& s : o.legs) world::DrawShape(img, view, s, world::kLegColor);
  for (const Beam& b : scan.beams) {
    if (!b.valid() || b.kind == HitKind::kNone) continue;
    const double a = scan.pose.theta + b.angle;
    const cv::Point2d p = view.ToPixel(c + b.range * Point2(std::cos(a), std::sin(a)));
    const cv::Scalar col = b.kind == HitKind::kWall              ? world::kWallHitColor
                           : b.cls == world::ObjectClass::kChair ? world::kChairHitColor
                                                                 : world::kTableHitColor;
    cv::circle(img, p, 3, col, -1, cv::LINE_AA);
  }
  // The observed 60 x 60 window and the robot.
  const Point2 o60 = WindowOrigin(c, kObservedSize);
  const double side = kObservedSize * kEgoResolution;
  cv::rectangle(img, view.ToPixel(o60), view.ToPixel(o60 + Point2(side, side)),
                cv::Scalar(120, 120, 120), 1);
  const int rr = static_cast<int>(RobotDescription{}.radius * pixels_per_meter);
  cv::circle(img, robot, rr, cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
  const Point2 head = c + 0.2 * Point2(std::cos(scan.pose.theta), std::sin(scan.pose.theta));
  cv::line(img, robot, view.ToPixel(head), cv::Scalar(0, 140, 255), 2, cv::LINE_AA);
  return img;
}

}  // namespace imaginav::sensing
