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
  world::DrawRobot(img, view, scan.pose, RobotDescription{}.radius);
  // Only what is drawn: the kinds of return this scan has, and the map's parts near it.
  bool table = false, chair = false, wall = false;
  for (const Beam& b : scan.beams) {
    if (!b.valid() || b.kind == HitKind::kNone) continue;
    wall = wall || b.kind == HitKind::kWall;
    chair = chair || (b.kind != HitKind::kWall && b.cls == world::ObjectClass::kChair);
    table = table || (b.kind != HitKind::kWall && b.cls == world::ObjectClass::kTable);
  }
  std::vector<world::LegendRow> legend = {
      {"robot and heading", world::kRobotColor, world::LegendMark::kLine},
      {"beam", world::kBeamColor, world::LegendMark::kLine}};
  if (table) legend.push_back({"return: table", world::kTableHitColor, world::LegendMark::kDisc});
  if (chair) legend.push_back({"return: chair", world::kChairHitColor, world::LegendMark::kDisc});
  if (wall) legend.push_back({"return: wall", world::kWallHitColor, world::LegendMark::kDisc});
  legend.push_back(
      {"observed 60 x 60 window", cv::Scalar(120, 120, 120), world::LegendMark::kLine});
  for (auto& r : world::MapLegend(map))
    if (r.label != "wall" || wall) legend.push_back(r);
  world::DrawScaleBar(img, view);
  return world::WithLegend(img, legend);
}

}  // namespace imaginav::sensing
